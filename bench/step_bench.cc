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
//
// Issue 21 adds (bench/RESULTS.md "Issue 21"):
//   peer/linear/N:    the "peer chain" of the issue, measured as the peer
//                     program's chain of bushings was: N masses of 1 kg,
//                     inertia 0.1 kg m^2, 0.5 m apart along x, the first
//                     fixed, gravity on, beams given by stiffness x = y = z
//                     = 1e6 N/m, rx = ry = rz = 1e4 N m/rad, damping ratio
//                     0.01, dt 1e-5 s, krash. It starts at rest and sags.
//   peer/kr/N:        the same chain with KR curves on x, z and ry of every
//                     beam (peer_kr_* below): every beam takes the
//                     nonlinear path.
//                     Both restart from t = 0 every 0.1 s of simulated time,
//                     so the steps measured are the first 0.1 s of the sag.
//   mixed/step:       the mixed model (MixedModel): 100 masses, 200 beams of
//                     which 50 (25 %) nonlinear, 30 crush springs, 4
//                     occupants with DRI and HIC, CFC60 filtering, dropped
//                     at 6 m/s; restarts every 0.1 s.
//   mixed/split:      the same run with its per-stage split: each step, the
//                     stages are also timed on a copy of the state just
//                     before the step (counters in ns per step):
//                       beams_linear, beams_nonlinear: ComputeBeamForces,
//                         trial and committed evaluation, on a copy of the
//                         Model holding only the linear blocks or only the
//                         nonlinear beams;
//                       springs: ComputeSpringForces, twice;
//                       newton_euler: ComputeAccelerations twice on a Model
//                         copy without beams and springs (rotations,
//                         prescribed loads, Newton-Euler);
//                       evaluations: ComputeAccelerations twice, whole;
//                       monitors: Monitors::Update (peaks, lag filters,
//                         CFC histories, DRI, ...);
//                       integrator: Step() less the two evaluations and the
//                         monitors (predictor, corrector, commit, checks):
//                         a difference, so it carries the noise of both;
//                       step: Step() itself.
//                     It reads Model fields (beam_blocks, beam_nonlinear_ids,
//                     nspring) and calls the stage functions directly; Step() itself
//                     is not instrumented.
//   mixed/finish:     the post-run part (CFC filter of the recorded
//                     histories, HIC, SI): Monitors::Finish after 0.1 s.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/beam.h"
#include "engine/dynamics.h"
#include "engine/fp_env.h"
#include "engine/ground.h"
#include "engine/simulation.h"
#include "scheduler/input/model_loader.h"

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

// --- issue 21: the peer chain ---------------------------------------------

// Ids "m3", "m3_7", built by appending: GCC 12's -Wrestrict misfires on
// "m" + std::to_string(k).
std::string Name(const char* prefix, int a, int b = -1) {
  std::string s = prefix;
  s += std::to_string(a);
  if (b >= 0) {
    s += '_';
    s += std::to_string(b);
  }
  return s;
}

// KR tables (type "kr": [deflection, KR]) of the nonlinear peer chain:
// full stiffness near zero, softening beyond; mirrored for negative
// deflections. The chain's sag loads z and ry within the first 0.1 s.
json PeerKrCurves() {
  return {{"peer_kr_x", {{"type", "kr"}, {"points", {{0.0, 1.0}, {1e-4, 1.0}, {1e-3, 0.3}, {1e-2, 0.1}}}}},
          {"peer_kr_z", {{"type", "kr"}, {"points", {{0.0, 1.0}, {1e-3, 1.0}, {1e-2, 0.3}, {0.1, 0.1}}}}},
          {"peer_kr_ry", {{"type", "kr"}, {"points", {{0.0, 1.0}, {2e-3, 1.0}, {2e-2, 0.3}, {0.2, 0.1}}}}}};
}

json PeerChain(int n, bool kr) {
  std::string name = Name("peer chain of ", n);
  if (kr) name += ", KR on x, z, ry";
  json doc = {{"schema", "openkrash.model/1"},
              {"name", name},
              {"units", "SI"},
              {"run", {{"t_end", 0.1}, {"dt", 1e-5}, {"output_dt", 0.1}, {"integrator", "krash"}}},
              {"masses", json::array()},
              {"beams", json::array()}};
  if (kr) doc["curves"] = PeerKrCurves();
  for (int k = 0; k < n; ++k) {
    json m = {{"id", Name("m", k)}, {"mass", 1.0}, {"inertia", {0.1, 0.1, 0.1}},
              {"position", {k * kSpacing, 0.0, 0.0}}};
    if (k == 0) m["fixed"] = true;
    doc["masses"].push_back(m);
  }
  const json stiffness = {{"x", 1e6}, {"y", 1e6}, {"z", 1e6}, {"rx", 1e4}, {"ry", 1e4}, {"rz", 1e4}};
  for (int k = 0; k + 1 < n; ++k) {
    json b = {{"id", Name("b", k)}, {"from", Name("m", k)},
              {"to", Name("m", k + 1)}, {"stiffness", stiffness}, {"damping_ratio", 0.01}};
    if (kr) b["kr"] = {{"x", "peer_kr_x"}, {"z", "peer_kr_z"}, {"ry", "peer_kr_ry"}};
    doc["beams"].push_back(b);
  }
  return doc;
}

// --- issue 21: the mixed model ---------------------------------------------

// A 10 x 10 floor grid of 50 kg masses 0.5 m apart (x along the rows, y
// across), 180 grid beams of the aluminium tube of Section() plus 20
// diagonals (every cell between rows 0-1 and 8-9, the end cells between
// rows 4-5): 200 beams. Every fourth
// beam is nonlinear (50, 25 %): in turn KR curves on x, z and ry (30 of
// them), a plastic hinge at both ends (10), a rupture check (10, with a
// limit the drop does not reach, so the beam count stays 200). Crush springs
// under rows 0, 5 and 9 (30). Masses of rows 0 and 9 are floor masses
// (accelerometer histories kept for the CFC filter); four in the middle are
// seats carrying occupants (DRI on z, HIC). CFC60, krash, dt 1e-5 s; the
// grid falls flat at 6 m/s with 10 m/s forward onto ground with friction
// 0.3.
json MixedModel() {
  const int n = 10;
  auto id = [](int i, int j) { return Name("m", i, j); };
  json curves = PeerKrCurves();
  curves["pad"] = {{"type", "crush_plateau"}, {"k", 2e6}, {"F_plateau", 2e4}, {"d_dense", 0.2}, {"k_dense", 2e7}};
  json doc = {{"schema", "openkrash.model/1"},
              {"name", "mixed: 100 masses, 200 beams (25 % nonlinear), 30 springs, 4 occupants"},
              {"units", "SI"},
              {"run", {{"t_end", 0.1}, {"dt", 1e-5}, {"output_dt", 1e-3}, {"integrator", "krash"},
                       {"filter", "CFC60"}}},
              {"initial", {{"velocity", {10.0, 0.0, 6.0}}, {"height", 0.0}}},
              {"ground", {{"friction", 0.3}}},
              {"curves", curves},
              {"masses", json::array()},
              {"beams", json::array()},
              {"springs", json::array()},
              {"occupants", json::array()}};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      json m = {{"id", id(i, j)}, {"mass", 50.0}, {"inertia", {1.0, 1.0, 1.0}},
                {"position", {kSpacing * j, kSpacing * i, -0.3}}};
      const bool seat = (i == 4 || i == 5) && (j == 4 || j == 5);
      if (i == 0 || i == n - 1) m["role"] = "floor";
      if (seat) m["role"] = "seat";
      doc["masses"].push_back(m);
      if (i == 0 || i == 5 || i == n - 1)
        doc["springs"].push_back({{"id", Name("sm", i, j)}, {"at", id(i, j)}, {"direction", "ground_normal"},
                                  {"length", 0.3}, {"crush", "pad"}});
      if (seat)
        doc["occupants"].push_back({{"id", Name("occm", i, j)}, {"mass", id(i, j)}, {"dri_axis", "z"}, {"hic", true}});
    }
  int nb = 0, nl = 0;
  auto beam = [&](const std::string& a, const std::string& b) {
    json bm = Beam(Name("b", nb), a, b);
    if (nb % 4 == 3) {
      switch (nl % 5) {
        case 0: case 1: case 2: bm["kr"] = {{"x", "peer_kr_x"}, {"z", "peer_kr_z"}, {"ry", "peer_kr_ry"}}; break;
        case 3: bm["hinges"] = {{{"end", "both"}, {"axis", "both"}, {"moment", 2000.0}}}; break;
        default: bm["rupture"] = {{"x", 0.05}}; break;
      }
      ++nl;
    }
    doc["beams"].push_back(bm);
    ++nb;
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (j + 1 < n) beam(id(i, j), id(i, j + 1));
      if (i + 1 < n) beam(id(i, j), id(i + 1, j));
    }
  for (int i : {0, 8})
    for (int j = 0; j + 1 < n; ++j) beam(id(i, j), id(i + 1, j + 1));
  for (int j : {0, n - 2}) beam(id(4, j), id(5, j + 1));
  return doc;
}

const Model& CompiledModel(const std::string& key, const std::function<json()>& make) {
  static std::map<std::string, std::unique_ptr<Model>> cache;
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  auto model = std::make_unique<Model>(openkrash::CompileModelJson(make(), "<" + key + ">", ""));
  return *cache.emplace(key, std::move(model)).first->second;
}

void PerBeamCounters(benchmark::State& state, const Model& model) {
  int nonlinear = 0;
  for (int b = 0; b < model.nbeam; ++b) nonlinear += model.beam_nonlinear[b] ? 1 : 0;
  state.counters["masses"] = model.nmass;
  state.counters["beams"] = model.nbeam;
  state.counters["nonlinear"] = nonlinear;
  state.counters["t_per_beam"] = benchmark::Counter(
      static_cast<double>(std::max(1, model.nbeam)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Steps as openkrash run does, restarting at t_end (outside the timing).
void BM_Restarting(benchmark::State& state, const Model& model) {
  auto sim = std::make_unique<Simulation>(model);
  const int64_t n_end = std::llround(model.t_end / model.dt);
  int64_t k = 0;
  for (auto _ : state) {
    if (k >= n_end) {
      state.PauseTiming();
      sim = std::make_unique<Simulation>(model);
      k = 0;
      state.ResumeTiming();
    }
    if (!sim->Step(++k % model.output_every == 0)) {
      state.SkipWithError(sim->failure().c_str());
      break;
    }
  }
  PerBeamCounters(state, model);
}

void BM_Peer(benchmark::State& state, bool kr) {
  const int n = static_cast<int>(state.range(0));
  const std::string key = std::string(kr ? "peer/kr/" : "peer/linear/") + std::to_string(n);
  BM_Restarting(state, CompiledModel(key, [&] { return PeerChain(n, kr); }));
}

const Model& Mixed() { return CompiledModel("mixed", [] { return MixedModel(); }); }

void BM_MixedStep(benchmark::State& state) { BM_Restarting(state, Mixed()); }

// The per-stage split (see the file comment). Each iteration copies the
// state about to be stepped (outside the timed intervals), times the stages
// on the copy, then steps the simulation itself.
void BM_MixedSplit(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  const Model& model = Mixed();
  Model linear_only = model;
  linear_only.beam_nonlinear_ids.clear();
  linear_only.beam_nl_blocks.clear();
  Model nonlinear_only = model;
  nonlinear_only.beam_blocks.clear();
  // No beams, no springs: an evaluation is then the rotations, the
  // prescribed loads and Newton-Euler.
  Model bodies_only = nonlinear_only;
  bodies_only.beam_nonlinear_ids.clear();
  bodies_only.beam_nl_blocks.clear();
  bodies_only.nspring = 0;
  auto sim = std::make_unique<Simulation>(model);
  const int64_t n_end = std::llround(model.t_end / model.dt);
  int64_t k = 0;
  const double h = model.dt;
  openkrash::State s = sim->state();
  openkrash::Workspace ws = sim->workspace();
  openkrash::Monitors mon = sim->monitors();
  // Per step, in ns: the stage times of that step (wall clock: a thread
  // CPU clock costs a system call of ~2 us here). The counters are the
  // medians over the steps, so the few steps another process interrupts
  // do not count.
  enum { kLin, kNl, kSpr, kNewton, kEval, kMon, kInteg, kStep, kStages };
  std::array<std::vector<double>, kStages> t;
  auto ns = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::nano>(b - a).count();
  };
  for (auto _ : state) {
    if (k >= n_end) {
      sim = std::make_unique<Simulation>(model);
      k = 0;
    }
    s = sim->state();
    ws = sim->workspace();
    // The monitors' copy is made once (its CFC histories are 6 MB) and
    // steps on its own; its record buffer wraps when full.
    if (mon.hist_n >= mon.hist_cap) mon.hist_n = 0;
    // The evaluations happen at the predicted and at the corrected state;
    // both are timed here at the state before the step (its cost is the
    // same: the same beams, the same branches within a step or so).
    const openkrash::FlushDenormals ftz;
    const auto t0 = Clock::now();
    ComputeBeamForces(linear_only, s.y, s.h, h, ws.h_trial, ws, openkrash::Evaluation::kTrial);
    ComputeBeamForces(linear_only, s.y, s.h, h, ws.h_trial, ws, openkrash::Evaluation::kCommit);
    const auto t1 = Clock::now();
    ComputeBeamForces(nonlinear_only, s.y, s.h, h, ws.h_trial, ws, openkrash::Evaluation::kTrial);
    ComputeBeamForces(nonlinear_only, s.y, s.h, h, ws.h_trial, ws, openkrash::Evaluation::kCommit);
    const auto t2 = Clock::now();
    ComputeSpringForces(model, s.t + h, s.y, s.h.springs, h, ws.h_trial.springs, ws);
    ComputeSpringForces(model, s.t + h, s.y, s.h.springs, h, ws.h_trial.springs, ws);
    const auto t3 = Clock::now();
    ComputeAccelerations(bodies_only, s.t + h, s.y, s.h, h, ws.h_trial, ws.f_trial, ws,
                         openkrash::Evaluation::kTrial);
    ComputeAccelerations(bodies_only, s.t + h, s.y, s.h, h, ws.h_trial, ws.f_trial, ws);
    const auto t4 = Clock::now();
    ComputeAccelerations(model, s.t + h, s.y, s.h, h, ws.h_trial, ws.f_trial, ws, openkrash::Evaluation::kTrial);
    ComputeAccelerations(model, s.t + h, s.y, s.h, h, ws.h_trial, ws.f_trial, ws);
    const auto t5 = Clock::now();
    mon.Update(model, s, ws);
    const auto t6 = Clock::now();
    const bool ok = sim->Step(++k % model.output_every == 0);
    const auto t7 = Clock::now();
    if (!ok) {
      state.SkipWithError(sim->failure().c_str());
      break;
    }
    const double eval = ns(t4, t5), mon_ns = ns(t5, t6), step = ns(t6, t7);
    t[kLin].push_back(ns(t0, t1));
    t[kNl].push_back(ns(t1, t2));
    t[kSpr].push_back(ns(t2, t3));
    t[kNewton].push_back(ns(t3, t4));
    t[kEval].push_back(eval);
    t[kMon].push_back(mon_ns);
    t[kInteg].push_back(step - eval - mon_ns);
    t[kStep].push_back(step);
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const char* names[kStages] = {"beams_linear", "beams_nonlinear", "springs",    "newton_euler",
                                "evaluations",  "monitors",        "integrator", "step"};
  for (int i = 0; i < kStages; ++i) state.counters[names[i]] = median(t[i]);  // ns per step
  int nonlinear = 0;
  for (int b = 0; b < model.nbeam; ++b) nonlinear += model.beam_nonlinear[b] ? 1 : 0;
  state.counters["beams"] = model.nbeam;
  state.counters["nonlinear"] = nonlinear;
  state.counters["springs_n"] = model.nspring;
}

// Post-run work of a 0.1 s run (10,001 steps of histories): CFC filter,
// HIC, SI, the summary. Per iteration: one Finish on a fresh copy.
void BM_MixedFinish(benchmark::State& state) {
  const Model& model = Mixed();
  Simulation sim(model);
  const int64_t n_end = std::llround(model.t_end / model.dt);
  for (int64_t k = 1; k <= n_end; ++k) sim.Step(k % model.output_every == 0);
  for (auto _ : state) {
    state.PauseTiming();
    openkrash::Monitors mon = sim.monitors();
    openkrash::RunSummary summary;
    state.ResumeTiming();
    mon.Finish(model, sim.state(), &summary);
    benchmark::DoNotOptimize(summary);
  }
  state.counters["steps"] = static_cast<double>(n_end);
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
  for (bool kr : {false, true}) {
    auto* b = benchmark::RegisterBenchmark(kr ? "peer/kr" : "peer/linear", BM_Peer, kr);
    b->ArgName("masses")->Unit(benchmark::kMicrosecond);
    for (int n : {100, 1000, 10000}) b->Arg(n);
  }
  benchmark::RegisterBenchmark("mixed/step", BM_MixedStep)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("mixed/split", BM_MixedSplit)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("mixed/finish", BM_MixedFinish)->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
