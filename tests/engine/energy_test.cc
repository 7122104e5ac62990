// Energy balance (engine/energy.h, docs/energy-balance.md): E_TOT = KE + PE + SE + DE +
// CE + FE - EW stays constant. Models are built as ModelSpec in C++ and
// compiled; each claim runs at two time steps and, where it matters, with
// both integrators.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "engine/compile.h"
#include "engine/energy.h"
#include "engine/simulation.h"
#include "engine/spec.h"

namespace openkrash {
namespace {

constexpr double kG = 9.80665;

MassSpec MakeMass(const std::string& id, double m, std::array<double, 3> I, Vec3Spec p, int index) {
  MassSpec ms;
  ms.id = id;
  ms.mass = m;
  ms.inertia = I;
  ms.path = "/masses/" + std::to_string(index);
  ms.position.xyz = p;
  ms.position.path = ms.path + "/position";
  return ms;
}

ModelSpec BaseSpec(double dt, double t_end, const std::string& integrator) {
  ModelSpec s;
  s.file = "energy_test.json";
  s.gravity = kG;
  s.run.dt = dt;
  s.run.output_dt = dt;
  s.run.t_end = t_end;
  s.run.integrator = integrator;
  return s;
}

// Largest |E_TOT - E_TOT(0)| over a run to t_end, with the final totals.
struct Balance {
  double drift_max = 0;
  EnergyTotals start, end;
};
Balance RunBalance(const Model& model) {
  Simulation sim(model);
  Balance b;
  b.start = ComputeEnergy(model, sim.state());
  while (sim.state().t < model.t_end - 0.5 * model.dt) {
    REQUIRE(sim.Step());
    const EnergyTotals e = ComputeEnergy(model, sim.state());
    b.drift_max = std::max(b.drift_max, std::abs(e.total - b.start.total));
    b.end = e;
  }
  return b;
}

// A 500 kg box on four crushable corner springs (elastic-perfectly-plastic,
// damped, with friction, acting along the ground normal) hitting the ground
// obliquely: forward and sinking speed, pitched nose down, rolled, spinning.
ModelSpec ObliqueBox(double dt, const std::string& integrator, bool soft_sloped,
                     const std::string& direction = "ground_normal") {
  ModelSpec s = BaseSpec(dt, 0.4, integrator);
  s.masses.push_back(MakeMass("box", 500, {80, 120, 170}, {0, 0, -1}, 0));
  CurveSpec c;
  c.id = "crush";
  c.type = "elastic_plastic";
  c.params = {{"k", 5e5}, {"Fy", 2e4}};
  c.path = "/curves/crush";
  s.curves.push_back(c);
  int k = 0;
  for (double x : {1.0, -1.0}) {
    for (double y : {0.6, -0.6}) {
      SpringSpec sp;
      sp.id = "corner" + std::to_string(k);
      sp.path = "/springs/" + std::to_string(k);
      ++k;
      sp.at = "box";
      sp.offset = {x, y, 0};
      sp.direction = direction;
      sp.length = 0.3;
      sp.crush = "crush";
      sp.damping = 3000;  // ζ ≈ 0.2 on one corner's share of the mass
      sp.friction = 0.4;
      s.springs.push_back(sp);
    }
  }
  s.initial.velocity = {8, 0, 6.096};
  s.initial.angular_velocity = {0.5, 0, 0.2};
  s.initial.pitch_deg = -6;
  s.initial.roll_deg = 4;
  s.initial.height = 0.0;
  if (soft_sloped) {
    s.ground.slope_deg = 10;
    s.ground.stiffness = 2e6;
  }
  return s;
}

TEST_CASE("an oblique crush impact with damping and friction keeps E_TOT within 0.5 % of "
          "the initial KE",
          "[energy]") {
  const std::string integrator = GENERATE(std::string("krash"), std::string("verlet"));
  const double dt = GENERATE(1e-4, 2.5e-5);
  const bool soft_sloped = GENERATE(false, true);
  CAPTURE(integrator, dt, soft_sloped);
  const Model model = Compile(ObliqueBox(dt, integrator, soft_sloped));
  const Balance b = RunBalance(model);
  const double ke0 = b.start.KE;
  CAPTURE(b.end.KE, b.end.PE, b.end.CE, b.end.DE, b.end.FE, b.drift_max);
  // Every sink is at work (each takes over 1 % of the initial KE) ...
  CHECK(b.end.CE > 0.01 * ke0);
  CHECK(b.end.DE > 0.01 * ke0);
  CHECK(b.end.FE > 0.01 * ke0);
  // ... and the books close: the brief's 0.5 % bound. The trapezoid work
  // integrals are second order; what is left is the integrator's own error
  // and the one-step lag at contact onset and the stick/slip switches.
  CHECK(b.drift_max < 0.005 * ke0);
}

TEST_CASE("a linear drop without dissipation conserves E_TOT with CE as the stored energy",
          "[energy]") {
  const double dt = GENERATE(1e-4, 2.5e-5);
  CAPTURE(dt);
  ModelSpec s = BaseSpec(dt, 0.05, "krash");
  s.masses.push_back(MakeMass("block", 100, {1, 1, 1}, {0, 0, -0.5}, 0));
  SpringSpec sp;
  sp.id = "pad";
  sp.path = "/springs/0";
  sp.at = "block";
  sp.length = 0.3;
  sp.stiffness = 1e6;
  s.springs.push_back(sp);
  s.initial.velocity = {0, 0, 6.096};
  s.initial.height = 0.0;
  const Model model = Compile(s);
  const Balance b = RunBalance(model);
  // 1e-4 of KE0: the krash scheme loses ~1e-6 per period at ω dt = 0.01
  // (docs/method.md); the trapezoid of F dδ on a linear spring is exact.
  CHECK(b.drift_max < 1e-4 * b.start.KE);
  CHECK(b.end.DE == 0);
  CHECK(b.end.FE == 0);
}

TEST_CASE("a prescribed force's work shows up as EW and balances the KE it gives",
          "[energy]") {
  const double dt = GENERATE(1e-4, 1e-3);
  CAPTURE(dt);
  ModelSpec s = BaseSpec(dt, 0.5, "krash");
  s.gravity = 0;
  MassSpec ms = MakeMass("sled", 10, {1, 1, 1}, {0, 0, -1}, 0);
  PrescribedSpec ps;
  ps.quantity = "force";
  ps.axis = "x";
  ps.frame = "ground";
  ps.table.points = {{0, 100}, {1, 100}};
  ps.table.path = "/masses/0/prescribed/force/0/table";
  ps.path = "/masses/0/prescribed/force/0";
  ms.prescribed.push_back(ps);
  s.masses.push_back(ms);
  const Model model = Compile(s);
  const Balance b = RunBalance(model);
  // W = F x = F (F/m) t²/2 = 125 J for 100 N on 10 kg over 0.5 s; exact
  // to round-off for a constant force under either quadrature.
  CHECK(b.end.EW == Approx(125.0).epsilon(1e-6));
  CHECK(b.end.KE == Approx(125.0).epsilon(1e-6));
  CHECK(b.drift_max < 1e-9 * 125.0);
}

// Known engine bug (reported with issue 3): a spring acting along a body
// axis that meets the ground tilted by α applies its load f along its axis
// while the books take CE = ∫ f dδ with δ = pen / cos α. The normal part
// f cos α then does only cos²α of the booked work, and the tangential part
// f sin α pushes sideways on a frictionless ground and does work that no
// term holds. Minimal case: one mass, one spring along body z through the
// c.g., pitched 30°, dropped vertically, no friction, gravity off. It
// should rebound straight up with E_TOT constant; fixed in ground.cc (normal reaction).
TEST_CASE("a tilted body-axis spring on frictionless ground pushes only along the normal and "
          "keeps E_TOT",
          "[energy]") {
  const double dt = GENERATE(1e-4, 2.5e-5);
  CAPTURE(dt);
  ModelSpec s = BaseSpec(dt, 0.1, "krash");
  s.gravity = 0;
  // Realistic pitch inertia: with 1 kg m² the block tumbles past the
  // strut's flat-angle cut-off within the run.
  s.masses.push_back(MakeMass("block", 100, {20, 20, 20}, {0, 0, -0.5}, 0));
  SpringSpec sp;
  sp.id = "strut";
  sp.path = "/springs/0";
  sp.at = "block";
  sp.direction = "z";
  sp.length = 0.3;
  sp.stiffness = 1e6;
  s.springs.push_back(sp);
  s.initial.velocity = {0, 0, 6.096};
  s.initial.pitch_deg = -30;
  s.initial.height = 0.0;
  const Model model = Compile(s);
  const Balance b = RunBalance(model);
  Simulation sim(model);
  while (sim.state().t < 0.1) REQUIRE(sim.Step());
  CAPTURE(b.drift_max, b.start.KE, sim.state().y.v_W[0].x(), sim.state().y.v_W[0].z());
  CHECK(b.drift_max < 0.005 * b.start.KE);
  CHECK(std::abs(sim.state().y.v_W[0].x()) < 0.01 * 6.096);  // no sideways push
}

// The same oblique box on body-axis (z) springs: closes once the bug above
// was fixed (ground.cc: the reaction acts along the normal).
TEST_CASE("an oblique crush impact on body-axis springs keeps E_TOT within 0.5 % of the "
          "initial KE",
          "[energy]") {
  const double dt = GENERATE(1e-4, 2.5e-5);
  CAPTURE(dt);
  const Model model = Compile(ObliqueBox(dt, "krash", false, "z"));
  const Balance b = RunBalance(model);
  CAPTURE(b.drift_max, b.start.KE);
  CHECK(b.drift_max < 0.005 * b.start.KE);
}

}  // namespace
}  // namespace openkrash
