// The kernel table (engine/simd/kernels.h): every instruction set this CPU
// has runs the same Simulation to the same bits as the scalar table (every
// lane pass one item at a time), through every pass in the table: the
// rotations and Newton-Euler, linear beams in full and part blocks, the
// KRASH predictor and corrector, and the monitors' readings (occupant
// masses with HIC and DRI), on a model with nonlinear beams and ground
// contact as well.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <vector>

#include "engine/beam.h"
#include "engine/restart.h"
#include "engine/simd/kernels.h"
#include "test_models.h"

using namespace openkrash;
using namespace openkrash::test;

namespace {

// Nine masses (two batches of four and a tail of one), eleven linear beams
// (two full blocks and a part block) and two KR beams, floor masses on
// crush springs, two occupants.
ModelSpec Frame() {
  ModelSpec s = Spec(0.004, 1e-5, "krash", 9.80665);
  s.ground.friction = 0.3;
  for (int i = 0; i < 9; ++i) {
    MassSpec m = Mass("m" + std::to_string(i), 3 + 0.2 * i,
                      {0.5 * (i % 3), 0.5 * (i / 3), -0.3 - 0.01 * i}, {0.2, 0.25, 0.3});
    m.products = {0.01, -0.005, 0.002};
    m.role = i < 3 ? "floor" : "other";
    s.masses.push_back(m);
  }
  s.curves.push_back({"kr", "kr", {{0.0, 1.0}, {1e-5, 1.0}, {1e-3, 0.2}}, {}, "", "", "/curves/kr"});
  s.curves.push_back({"crush", "load_deflection", {{0, 0}, {0.002, 2e3}, {1, 2e3}}, {}, "", "", "/curves/crush"});
  const int pairs[13][2] = {{0, 1}, {1, 2}, {3, 4}, {4, 5}, {6, 7}, {7, 8}, {0, 3},
                            {3, 6}, {1, 4}, {4, 7}, {2, 5}, {5, 8}, {0, 8}};
  for (int k = 0; k < 13; ++k) {
    BeamSpec b = Beam("b" + std::to_string(k), "m" + std::to_string(pairs[k][0]),
                      "m" + std::to_string(pairs[k][1]), {}, k % 2 ? "fixed-pinned" : "fixed-fixed", 0.02);
    if (k >= 11) b.kr = {{"x", "kr"}};
    s.beams.push_back(b);
  }
  for (int i = 0; i < 3; ++i) {
    SpringSpec sp;
    sp.id = "s" + std::to_string(i);
    sp.at = "m" + std::to_string(i);
    sp.length = 0.3 + 0.001;
    sp.crush = "crush";
    sp.path = "/springs/" + std::to_string(i);
    s.springs.push_back(sp);
  }
  for (int o = 0; o < 2; ++o) {
    OccupantSpec oc;
    oc.id = "o" + std::to_string(o);
    oc.mass = "m" + std::to_string(4 + o);
    oc.hic = true;
    oc.path = "/occupants/" + std::to_string(o);
    s.occupants.push_back(oc);
  }
  s.initial.velocity = {1.0, 0.3, 2.5};
  s.initial.angular_velocity = {0.4, -0.6, 0.2};
  return s;
}

// The whole run state (restart.h: State, Monitors, the per-beam outputs)
// after the run.
std::vector<double> Run(const Model& m, simd::Isa isa) {
  Simulation sim(m, simd::KernelsFor(isa));
  const int64_t n = std::llround(m.t_end / m.dt);
  for (int64_t k = 0; k < n; ++k) REQUIRE(sim.Step());
  return SaveRunState(sim);
}

}  // namespace

TEST_CASE("every kernel table runs a model to the bits of the scalar table", "[simd]") {
  const Model m = Compile(Frame());
  REQUIRE(m.beam_blocks.size() == 3);
  REQUIRE(m.beam_nonlinear_ids.size() == 2);
  const std::vector<double> scalar = Run(m, simd::Isa::kScalar);
  for (simd::Isa isa : {simd::Isa::kSse2, simd::Isa::kAvx2, simd::Isa::kAvx512}) {
    INFO(simd::IsaName(isa));
    if (!simd::CpuSupports(isa)) {
      WARN("this CPU cannot run " << simd::IsaName(isa) << ": not checked");
      continue;
    }
    const std::vector<double> run = Run(m, isa);
    REQUIRE(run.size() == scalar.size());
    CHECK(std::memcmp(run.data(), scalar.data(), run.size() * sizeof(double)) == 0);
  }
  // The run moves: the state is not the initial one.
  Simulation start(m, simd::KernelsFor(simd::Isa::kScalar));
  CHECK(SaveRunState(start) != scalar);
}

TEST_CASE("the kernel table is the one chosen for the Simulation", "[simd]") {
  const Model m = Compile(Frame());
  for (simd::Isa isa : {simd::Isa::kScalar, simd::Isa::kSse2}) {
    Simulation sim(m, simd::KernelsFor(isa));
    CHECK(sim.workspace().kernels->isa == isa);
  }
  Simulation def(m);
  CHECK(def.workspace().kernels == &simd::DefaultKernels());
  CHECK(simd::DefaultKernels().isa == simd::DetectIsa());
  CHECK(simd::CpuSupports(simd::DetectIsa()));
}

namespace {

// A whip: a fixed root and a chain of eight masses spun fast about z, on
// soft beams, so the beam ends turn far from their chords (rotation
// vectors past 0.1 rad: the lane passes' large-angle fallbacks, QuatLog's
// atan2 and the closed-form tangent, run on some lanes) and the hinged,
// KR-softened beams bend into their nonlinear range; one ruptures, so
// its block's other beams go one at a time (the scalar path inside every
// table, which must be baseline code: nonlinear_beam.h OneLane).
ModelSpec Whip() {
  ModelSpec s = Spec(0.02, 1e-5, "krash", 0);
  MassSpec root = Mass("root", 5, {0, 0, 0});
  root.fixed = true;
  s.masses.push_back(root);
  for (int i = 1; i <= 8; ++i)
    s.masses.push_back(Mass("m" + std::to_string(i), 0.5, {0.2 * i, 0, 0}, {0.01, 0.01, 0.01}));
  s.curves.push_back({"kr", "kr", {{0.0, 1.0}, {0.02, 1.0}, {0.5, 0.3}}, {}, "", "", "/curves/kr"});
  Section soft;
  soft.Iy = soft.Iz = 2e-11;
  soft.J = 4e-11;
  for (int i = 0; i < 8; ++i) {
    BeamSpec b = Beam("b" + std::to_string(i), i == 0 ? "root" : "m" + std::to_string(i),
                      "m" + std::to_string(i + 1), soft, "fixed-fixed", 0.01);
    if (i % 2 == 1) b.kr = {{"rz", "kr"}, {"y", "kr"}};
    if (i % 4 == 3) b.hinges.push_back({"both", "both", 0.05, "/beams/" + std::to_string(i) + "/hinges/0"});
    if (i == 1) {
      // Ruptures part way: its block then runs lane by lane.
      RuptureSpec r;
      r.limits = {{"rz", 0.05}};
      b.rupture = r;
    }
    s.beams.push_back(b);
  }
  s.initial.angular_velocity = {0, 0, 40.0};
  return s;
}

}  // namespace

TEST_CASE("every kernel table gives the scalar table's bits at large beam rotations", "[simd]") {
  const Model m = Compile(Whip());
  REQUIRE(m.beam_blocks.size() == 1);
  REQUIRE(m.beam_nl_blocks.size() == 1);
  // The run reaches the large-angle branches (else the test shows nothing).
  {
    Simulation sim(m, simd::KernelsFor(simd::Isa::kScalar));
    double th_max = 0;
    const int64_t n = std::llround(m.t_end / m.dt);
    for (int64_t k = 0; k < n; ++k) {
      REQUIRE(sim.Step());
      for (int b = 0; b < m.nbeam; ++b) {
        const BeamState h = GetBeamHistory(m, sim.state().h, b);
        for (int c : {1, 4})
          th_max = std::max(th_max, std::sqrt(h.q[c] * h.q[c] + h.q[c + 1] * h.q[c + 1] +
                                              h.q[c + 2] * h.q[c + 2]));
      }
    }
    INFO("largest end rotation " << th_max << " rad");
    CHECK(th_max > 0.3);
    const int b5 = 1;
    REQUIRE(m.beam_nl_slot[b5] >= 0);
    const BeamState h5 = GetBeamHistory(m, sim.state().h, b5);
    CHECK(h5.ruptured);
    CHECK(h5.ruptured_at < 0.5 * m.t_end);
  }
  const std::vector<double> scalar = Run(m, simd::Isa::kScalar);
  for (simd::Isa isa : {simd::Isa::kSse2, simd::Isa::kAvx2, simd::Isa::kAvx512}) {
    INFO(simd::IsaName(isa));
    if (!simd::CpuSupports(isa)) continue;
    const std::vector<double> run = Run(m, isa);
    REQUIRE(run.size() == scalar.size());
    size_t first = run.size();
    for (size_t i = 0; i < run.size() && first == run.size(); ++i)
      if (std::memcmp(&run[i], &scalar[i], sizeof(double)) != 0) first = i;
    INFO("first differing value " << first << " of " << run.size());
    CHECK(first == run.size());
  }
}
