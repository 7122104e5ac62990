// Cost of one integration step (Simulation::Step) for chains and grids of
// masses joined by linear beams, 10 to 10,000 masses, with both integrators.
//
// Target (issue 2): at most 150 ns per beam per step with the krash
// integrator, cost growing linearly with size. The krash step evaluates the
// forces twice (predictor and committed state), verlet once.
//
//   chain/N: N masses 0.5 m apart hanging straight down (+z) from a fixed
//            top mass, joined by fixed-fixed aluminium tubes; every free mass
//            starts with 1 m/s sideways, so the chain swings and bends.
//   grid/n:  an n x n grid in the x-z plane, beams along x and z, the top
//            row fixed, 1 m/s out of plane: a hanging plate that flaps.
// Gravity is on. dt is a quarter of the stable estimate of the model
// (model.dt_stable, as printed by `openkrash check`).
//
// Steps go as RunSimulation's do: Step(output) is true only on output
// steps (output_dt = 1 s here, so hardly ever), and each step runs with
// subnormals flushed to zero (engine/fp_env.h).
//
// Counters: t_per_beam = CPU time per step / beams; max_disp = largest
// displacement of a mass at the end (the structure does move).
//
// Comparing two builds on a shared machine: bench/compare_step.sh (three
// copies of each binary, alternated, best of all runs).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/simulation.h"
#include "scheduler/model_loader.h"

namespace {

using json = nlohmann::json;
using openkrash::Model;
using openkrash::Simulation;

constexpr double kSpacing = 0.5;  // m between neighbouring masses

json Section() {
  // A 2 mm wall aluminium tube of about 64 mm diameter.
  return {{"E", 7.1e10}, {"G", 2.7e10}, {"A", 4e-4}, {"Iy", 2e-7}, {"Iz", 2e-7}, {"J", 4e-7}};
}

json Base(const std::string& name, const std::string& integrator, double dt) {
  return {{"schema", "openkrash.model/1"},
          {"name", name},
          {"units", "SI"},
          {"run", {{"t_end", 1.0}, {"dt", dt}, {"output_dt", 1.0}, {"integrator", integrator}}},
          {"initial", {{"velocity", {0.0, 1.0, 0.0}}}},
          {"masses", json::array()},
          {"beams", json::array()}};
}

json Mass(const std::string& id, double x, double z, bool fixed) {
  json m = {{"id", id}, {"mass", 10.0}, {"inertia", {0.2, 0.2, 0.2}}, {"position", {x, 0.0, z}}};
  if (fixed) m["fixed"] = true;
  return m;
}

json Beam(const std::string& id, const std::string& from, const std::string& to) {
  return {{"id", id}, {"from", from}, {"to", to}, {"section", Section()},
          {"ends", "fixed-fixed"}, {"damping_ratio", 0.02}};
}

json ChainModel(int n, const std::string& integrator, double dt) {
  json doc = Base("chain of " + std::to_string(n), integrator, dt);
  for (int k = 0; k < n; ++k)
    doc["masses"].push_back(Mass("m" + std::to_string(k), 0.0, k * kSpacing, k == 0));
  for (int k = 0; k + 1 < n; ++k)
    doc["beams"].push_back(Beam("b" + std::to_string(k), "m" + std::to_string(k),
                                "m" + std::to_string(k + 1)));
  return doc;
}

json GridModel(int side, const std::string& integrator, double dt) {
  json doc = Base("grid " + std::to_string(side) + "x" + std::to_string(side), integrator, dt);
  auto id = [](int r, int c) { return "m" + std::to_string(r) + "_" + std::to_string(c); };
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c)
      doc["masses"].push_back(Mass(id(r, c), c * kSpacing, r * kSpacing, r == 0));
  int nb = 0;
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) {
      if (c + 1 < side) doc["beams"].push_back(Beam("b" + std::to_string(nb++), id(r, c), id(r, c + 1)));
      if (r + 1 < side) doc["beams"].push_back(Beam("b" + std::to_string(nb++), id(r, c), id(r + 1, c)));
    }
  return doc;
}

// Models are compiled once per (shape, size, integrator) and kept: Google
// Benchmark calls each benchmark function several times.
const Model& GetModel(bool grid, int size, const std::string& integrator) {
  static std::map<std::tuple<bool, int, std::string>, std::unique_ptr<Model>> cache;
  auto key = std::make_tuple(grid, size, integrator);
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  auto build = [&](double dt) {
    const json doc = grid ? GridModel(size, integrator, dt) : ChainModel(size, integrator, dt);
    return openkrash::CompileModelJson(doc, "<bench>", "");
  };
  // First pass for the stable estimate, second at a quarter of it.
  const Model probe = build(1e-6);
  auto model = std::make_unique<Model>(build(0.25 * probe.dt_stable));
  return *cache.emplace(key, std::move(model)).first->second;
}

void BM_Step(benchmark::State& state, bool grid, const std::string& integrator) {
  const int size = static_cast<int>(state.range(0));
  const Model& model = GetModel(grid, size, integrator);
  Simulation sim(model);
  int64_t k = 0;
  for (auto _ : state) {
    // As RunSimulation steps: per-beam outputs only on output steps.
    if (!sim.Step(++k % model.output_every == 0)) {
      state.SkipWithError(sim.failure().c_str());
      break;
    }
  }
  double max_disp = 0;
  for (int i = 0; i < model.nmass; ++i)
    max_disp = std::max(max_disp, (sim.state().y.p_W[i] - model.init_p[i]).norm());
  state.counters["masses"] = model.nmass;
  state.counters["beams"] = model.nbeam;
  state.counters["dt_us"] = model.dt * 1e6;
  state.counters["max_disp"] = max_disp;  // m, printed with an SI prefix (m = milli)
  // CPU time per beam per step, in seconds (printed with an SI prefix).
  state.counters["t_per_beam"] = benchmark::Counter(
      static_cast<double>(model.nbeam), benchmark::Counter::kIsIterationInvariantRate |
                                            benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  for (const char* integrator : {"krash", "verlet"}) {
    for (bool grid : {false, true}) {
      const std::string name = std::string(grid ? "grid" : "chain") + "/" + integrator;
      auto* b = benchmark::RegisterBenchmark(name.c_str(), BM_Step, grid, std::string(integrator));
      b->ArgName(grid ? "side" : "masses")->Unit(benchmark::kMicrosecond);
      // Grids of side 3, 10, 32, 100: 9, 100, 1024, 10000 masses.
      const std::vector<int> sizes = grid ? std::vector<int>{3, 10, 32, 100}
                                          : std::vector<int>{10, 100, 1000, 10000};
      for (int n : sizes) b->Arg(n);
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
