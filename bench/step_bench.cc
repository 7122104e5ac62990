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

// A light airplane for the landing-gear and aerodynamics cost (issue 16):
// a fuselage of n masses 0.5 m apart along x with two wing masses on spars
// from its middle, resting on three ground contacts (nose under the first
// fuselage mass, mains under the wings) and a tail bumper spring, rolling
// at 30 m/s on level ground with friction 0.02, balanced at the start
// (initial.balance). `parts`: 1 = the three contacts are oleo
// struts with tires (metering pin on the nose, seal friction), else linear
// springs of the tires' stiffness; 2 = an aerodynamic surface carries part
// of the weight; 3 = both; 0 = neither.
json AirplaneModel(int n, int parts, const std::string& integrator, double dt) {
  json doc = Base("airplane " + std::to_string(n) + " parts " + std::to_string(parts), integrator, dt);
  doc["gravity"] = 9.80665;
  doc["initial"] = {{"velocity", {30.0, 0.0, 0.0}}, {"height", 0.0}, {"balance", true}};
  doc["ground"] = {{"friction", 0.02}};  // rolling: braking at 0.3 g noses it over
  for (int k = 0; k < n; ++k) {
    json m = Mass("f" + std::to_string(k), k * kSpacing, -1.2, false);
    m["mass"] = 100.0;
    m["inertia"] = {20.0, 20.0, 20.0};
    doc["masses"].push_back(m);
  }
  const std::string mid = "f" + std::to_string(n / 2);
  for (int side : {-1, 1}) {
    json w = {{"id", side < 0 ? "wing_l" : "wing_r"}, {"mass", 100.0}, {"inertia", {30.0, 10.0, 35.0}},
              {"position", {(n / 2) * kSpacing, 2.0 * side, -1.5}}};
    doc["masses"].push_back(w);
  }
  // Fuselage and spars a hundred times stiffer in bending than the chain's
  // tubes: with those the wing spars fold under the gear loads.
  auto stiff = [](json b) {
    b["section"] = {{"E", 7.1e10}, {"G", 2.7e10}, {"A", 2e-3}, {"Iy", 2e-5}, {"Iz", 2e-5}, {"J", 4e-5}};
    return b;
  };
  for (int k = 0; k + 1 < n; ++k)
    doc["beams"].push_back(stiff(Beam("b" + std::to_string(k), "f" + std::to_string(k), "f" + std::to_string(k + 1))));
  doc["beams"].push_back(stiff(Beam("spar_l", mid, "wing_l")));
  doc["beams"].push_back(stiff(Beam("spar_r", mid, "wing_r")));
  // The three tires touch the ground together.
  doc["nodes"] = json::array({{{"id", "nose_pt"}, {"mass", "f0"}, {"offset", {0.0, 0.0, 0.3}}},
                              {{"id", "main_l_pt"}, {"mass", "wing_l"}, {"offset", {0.0, 0.0, 0.6}}},
                              {{"id", "main_r_pt"}, {"mass", "wing_r"}, {"offset", {0.0, 0.0, 0.6}}}});
  doc["springs"] = json::array();
  for (const char* at : {"nose_pt", "main_l_pt", "main_r_pt"}) {
    json sp = {{"id", std::string(at).substr(0, std::string(at).size() - 3)}, {"at", at},
               {"direction", "z"}, {"length", 0.4}};
    if (parts & 1) {
      sp.update({{"type", "oleo"}, {"piston_area", 0.004}, {"p0", 1.0e6}, {"v0", 0.0012}, {"stroke", 0.2},
                 {"seal_friction", 150.0}, {"tire", {{"stiffness", 2e5}}}});
      sp["orifice"] = std::string(at) == "nose_pt"
                          ? json{{"cd", 0.7}, {"metering_pin", {{0.0, 5e-4}, {0.2, 2e-4}}}}
                          : json{{"cd", 0.7}, {"area", 4e-4}};
    } else {
      sp["stiffness"] = 2e5;
    }
    doc["springs"].push_back(sp);
  }
  // A tail bumper under the last fuselage mass, the same in both variants.
  doc["nodes"].push_back({{"id", "tail_pt"}, {"mass", "f" + std::to_string(n - 1)}, {"offset", {0.0, 0.0, 0.3}}});
  doc["springs"].push_back({{"id", "tail"}, {"at", "tail_pt"}, {"direction", "z"}, {"length", 0.4},
                            {"stiffness", 2e5}});
  if (parts & 2)
    doc["aero"] = {{"at", json::array({json::array({"wing_l", 0.4}), json::array({"wing_r", 0.4}),
                                       json::array({mid, 0.2})})},
                   {"reference_area", 10.0}, {"reference_chord", 1.4}, {"CL0", 0.2}, {"CL_alpha", 5.0},
                   {"CD0", 0.03}, {"CD_alpha2", 0.5}, {"Cm0", 0.0}, {"Cm_alpha", -0.5}, {"Cm_q", -8.0}};
  return doc;
}

const Model& GetAirplane(int n, int parts, const std::string& integrator) {
  static std::map<std::tuple<int, int, std::string>, std::unique_ptr<Model>> cache;
  auto key = std::make_tuple(n, parts, integrator);
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  auto build = [&](double dt) {
    return openkrash::CompileModelJson(AirplaneModel(n, parts, integrator, dt), "<bench>", "");
  };
  const Model probe = build(1e-6);
  auto model = std::make_unique<Model>(build(0.25 * probe.dt_stable));
  return *cache.emplace(key, std::move(model)).first->second;
}

// Per step, with and without gear and aerodynamics (`parts`); counters as BM_Step's,
// plus the struts in contact at the end (the strut solve did run).
void BM_Airplane(benchmark::State& state, const std::string& integrator) {
  const int n = static_cast<int>(state.range(0));
  const int parts = static_cast<int>(state.range(1));
  const Model& model = GetAirplane(n, parts, integrator);
  auto sim = std::make_unique<Simulation>(model);
  int64_t k = 0;
  int contact = 0;
  for (auto _ : state) {
    if (!sim->Step(++k % model.output_every == 0)) {
      state.SkipWithError(sim->failure().c_str());
      break;
    }
    // Every simulated second (30 m of runway) back to the start, untimed.
    if (sim->state().t > 1.0) {
      state.PauseTiming();
      contact = 0;
      for (const auto& sp : sim->state().h.springs) contact += sp.in_contact;
      sim = std::make_unique<Simulation>(model);
      state.ResumeTiming();
    }
  }
  int stroking = 0;
  for (const auto& sp : sim->state().h.springs) stroking += sp.gear.stroke > 0;
  if (contact == 0)
    for (const auto& sp : sim->state().h.springs) contact += sp.in_contact;
  state.counters["stroking"] = stroking;  // struts off their extension stop
  state.counters["masses"] = model.nmass;
  state.counters["dt_us"] = model.dt * 1e6;
  state.counters["in_contact"] = contact;
  state.counters["t_per_beam"] = benchmark::Counter(
      static_cast<double>(model.nbeam), benchmark::Counter::kIsIterationInvariantRate |
                                            benchmark::Counter::kInvert);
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
  for (const char* integrator : {"krash", "verlet"}) {
    const std::string name = std::string("airplane/") + integrator;
    auto* b = benchmark::RegisterBenchmark(name.c_str(), BM_Airplane, std::string(integrator));
    b->ArgNames({"fuselage", "parts"})->Unit(benchmark::kMicrosecond);
    for (int n : {8, 48})
      for (int g : {0, 1, 2, 3}) b->Args({n, g});
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
