// Initial balance (engine/balance.cc): a model starts in static equilibrium,
// with its beams and springs preloaded, so that nothing rings.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "engine/balance.h"
#include "engine/beam.h"
#include "engine/compile.h"
#include "engine/diagnostics.h"
#include "engine/gear.h"
#include "engine/simulation.h"
#include "engine/spec.h"
#include "test_models.h"

namespace openkrash {
namespace {

constexpr double kG = 9.80665;

// Three masses in a triangle joined by aluminium tubes, each resting on its
// own ground spring (two linear, one a crush curve), the tips touching the
// ground: unequal masses and springs, so the frame tilts and its beams
// carry load at rest.
ModelSpec Frame(bool balance) {
  ModelSpec s = test::Spec(0.05, 1e-5, "krash", kG);
  s.masses.push_back(test::Mass("a", 100, {0, 0, -0.5}, {5, 5, 5}));
  s.masses.push_back(test::Mass("b", 250, {2, 0, -0.5}, {8, 8, 8}));
  s.masses.push_back(test::Mass("c", 150, {1, 1.5, -0.5}, {6, 6, 6}));
  test::Section tube;
  tube.A = 4e-4, tube.Iy = tube.Iz = 2e-7, tube.J = 4e-7;
  s.beams.push_back(test::Beam("ab", "a", "b", tube, "fixed-fixed", 0.02));
  s.beams.push_back(test::Beam("bc", "b", "c", tube, "fixed-fixed", 0.02));
  s.beams.push_back(test::Beam("ca", "c", "a", tube, "fixed-fixed", 0.02));
  CurveSpec pad;
  pad.id = "pad";
  pad.type = "load_deflection";
  pad.points = {{0, 0}, {0.01, 3000}, {0.1, 9000}};
  pad.path = "/curves/pad";
  s.curves.push_back(pad);
  const char* at[3] = {"a", "b", "c"};
  for (int k = 0; k < 3; ++k) {
    SpringSpec sp;
    sp.id = std::string("leg_") + at[k];
    sp.at = at[k];
    sp.length = 0.3;
    if (k == 2) sp.crush = "pad";
    else sp.stiffness = k == 0 ? 2e5 : 4e5;
    sp.path = "/springs/" + std::to_string(k);
    s.springs.push_back(sp);
  }
  s.initial.height = 0.0;
  s.initial.balance = balance;
  return s;
}

// Largest | |accelerometer| - 1 g | over the run, in g.
double Ringing(const Model& m) {
  Simulation sim(m);
  double worst = 0;
  auto look = [&](const Simulation& sm) {
    for (int i = 0; i < m.nmass; ++i)
      worst = std::max(worst, std::abs(sm.monitors().accel_B[i].norm() / kG - 1.0));
  };
  look(sim);
  test::RunSteps(sim, look);
  return worst;
}

TEST_CASE("a three-mass frame balanced on three springs reads 1 g within 1e-3 g for 50 ms, and rings "
          "without the balance",
          "[balance]") {
  const Model m = Compile(Frame(true));
  REQUIRE(m.balanced);
  double worst_residual = 0;
  for (int i = 0; i < m.nmass; ++i)
    worst_residual = std::max({worst_residual, m.balance_residual_g[i], m.balance_residual_rot_g[i]});
  INFO("Newton steps " << m.balance_iterations << ", largest residual " << worst_residual << " g");
  CHECK(worst_residual < kBalanceTolerance_g);
  const double balanced = Ringing(m);
  const double unbalanced = Ringing(Compile(Frame(false)));
  INFO("balanced " << balanced << " g, unbalanced " << unbalanced << " g");
  CHECK(balanced < 1e-3);
  CHECK(unbalanced > 1e-2);
  // The springs carry the weight: their loads sum to m g, and the beams are
  // preloaded (the frame is not evenly supported).
  Simulation sim(m);
  double sum = 0;
  for (const SpringState& sp : sim.state().h.springs) sum += sp.force;
  CHECK(sum == Approx(500 * kG).epsilon(1e-8));
  double strain = 0;
  for (int b = 0; b < m.nbeam; ++b) strain += GetBeamHistory(m, sim.state().h, b).strain_work;
  CHECK(strain > 0);
}

TEST_CASE("a mass balanced on an oleo strut and tire sits at the closed-form static stroke", "[balance][gear]") {
  ModelSpec s = test::Spec(0.05, 1e-5, "krash", kG);
  s.masses.push_back(test::Mass("body", 1000, {0, 0, -1.0}, {100, 100, 100}));
  SpringSpec g;
  g.id = "gear";
  g.at = "body";
  g.length = 0.8;
  g.type = "oleo";
  g.path = "/springs/0";
  OleoSpec o;
  o.piston_area = 0.01, o.p0 = 5e5, o.v0 = 0.004, o.n = 1.1, o.stroke = 0.3;
  o.has_orifice = true, o.cd = 0.7, o.orifice_area = 7e-4, o.orifice_path = "/springs/0/orifice";
  o.seal_friction = 300;
  o.has_tire = true, o.tire_stiffness = 4e5, o.tire_path = "/springs/0/tire";
  g.oleo = o;
  s.springs.push_back(g);
  s.initial.height = 0.0;
  s.initial.balance = true;
  const Model m = Compile(s);
  const double W = 1000 * kG;
  const double s_static = OleoStaticStroke(m.gear[0], W);
  // A_p (p0 (V0/(V0 - A_p s))^n - p_atm) = W, inverted by hand:
  const double s_hand = 0.004 / 0.01 * (1 - std::pow(5e5 / (W / 0.01 + 101325), 1 / 1.1));
  REQUIRE(s_static == Approx(s_hand).epsilon(1e-12));
  Simulation sim(m);
  const GearState& gs = sim.state().h.springs[0].gear;
  CHECK(gs.stroke == Approx(s_hand).epsilon(1e-8));
  CHECK(gs.tire_deflection == Approx(W / 4e5).epsilon(1e-8));
  // Seal friction and orifice see no motion: the run stays at rest.
  CHECK(Ringing(m) < 1e-6);
}

TEST_CASE("a flying model with all its lift on the wing is balanced with the fuselage hung from it",
          "[balance]") {
  ModelSpec s = test::Spec(0.05, 1e-5, "krash", kG);
  s.masses.push_back(test::Mass("wing", 200, {0, 0, -3}, {50, 20, 60}));
  s.masses.push_back(test::Mass("body", 800, {0, 0, -2}, {100, 300, 300}));
  s.masses[0].lift_force = 1000 * kG;  // the whole weight
  test::Section tube;
  tube.A = 1e-3, tube.Iy = tube.Iz = 1e-6, tube.J = 2e-6;
  s.beams.push_back(test::Beam("pylon", "wing", "body", tube, "fixed-fixed", 0.02));
  s.initial.velocity = {60, 0, 0};
  s.initial.balance = true;
  const Model m = Compile(s);
  Simulation sim(m);
  // The pylon carries the body's weight in tension.
  const BeamState h = GetBeamHistory(m, sim.state().h, 0);
  CHECK(h.g[0] == Approx(800 * kG).epsilon(1e-8));
  // Nothing accelerates.
  double worst = 0;
  test::RunSteps(sim, [&](const Simulation& sm) {
    for (int i = 0; i < 2; ++i) worst = std::max(worst, sm.state().f.a_W[i].norm() / kG);
  });
  CHECK(worst < 1e-6);
}

TEST_CASE("a trimmed airplane is balanced with its drag relieved along the path, an untrimmed one refused",
          "[balance][aero]") {
  const double V = 60, rho = 1.225, S = 16, c = 1.5, q = 0.5 * rho * V * V;
  const double CL0 = 0.2, CLa = 5.0, CD0 = 0.03, Cma = -1.0;
  const double alpha = (1000 * kG / (q * S) - CL0) / CLa;  // trim: lift = weight
  auto plane = [&](double pitch) {
    ModelSpec s = test::Spec(0.05, 1e-4, "krash", kG);
    s.masses.push_back(test::Mass("plane", 1000, {0, 0, -100}, {1500, 2000, 3000}));
    AeroSpec a;
    a.at = {{"plane", 1.0}};
    a.air_density = rho, a.reference_area = S, a.reference_chord = c;
    a.CL0 = CL0, a.CL_alpha = CLa, a.CD0 = CD0, a.Cm0 = -Cma * alpha, a.Cm_alpha = Cma, a.Cm_q = -8;
    a.path = "/aero";
    s.aero.push_back(a);
    s.initial.velocity = {V, 0, 0};
    s.initial.pitch_deg = pitch / kDegToRad;
    s.initial.balance = true;
    return s;
  };
  const Model m = Compile(plane(alpha));
  CHECK(m.balanced);
  CHECK(m.balance_path_deceleration == Approx(-q * S * CD0 / 1000).epsilon(1e-8));
  // Two degrees off trim: lift and pitching moment have no equilibrium.
  try {
    Compile(plane(alpha + 2 * kDegToRad));
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("/initial/balance: no static equilibrium found"));
  }
}

TEST_CASE("the balance refuses a model that nothing holds up", "[balance][input]") {
  ModelSpec s = Frame(true);
  s.initial.height = 0.1;  // springs off the ground
  try {
    Compile(s);
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("test.json:/initial/balance: no static equilibrium found"));
    CHECK_THAT(std::string(e.what()), Catch::Contains("nothing holds the model up"));
  }
}

}  // namespace
}  // namespace openkrash
