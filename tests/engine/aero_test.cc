// Aerodynamic loads (engine/aero.cc, docs/gear-and-aero.md) against closed
// forms: trimmed flight, lift with V², drag deceleration, pitch stability.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "engine/aero.h"
#include "engine/compile.h"
#include "engine/diagnostics.h"
#include "engine/energy.h"
#include "engine/simulation.h"
#include "engine/spec.h"
#include "test_models.h"

namespace openkrash {
namespace {

constexpr double kG = 9.80665;
constexpr double kRho = 1.225, kS = 16.0, kC = 1.5, kMass = 1000.0, kIyy = 2000.0;

AeroSpec Surface(double CL0, double CLa, double CD0, double CDa2, double Cm0 = 0, double Cma = 0,
                 double Cmq = 0) {
  AeroSpec a;
  a.at = {{"plane", 1.0}};
  a.air_density = kRho;
  a.reference_area = kS;
  a.reference_chord = kC;
  a.CL0 = CL0, a.CL_alpha = CLa, a.CD0 = CD0, a.CD_alpha2 = CDa2;
  a.Cm0 = Cm0, a.Cm_alpha = Cma, a.Cm_q = Cmq;
  a.path = "/aero";
  return a;
}

// One airplane mass flying along ground x at V, pitched by theta (rad).
ModelSpec Flight(double V, double theta, const AeroSpec& a, double gravity, double t_end, double dt) {
  ModelSpec s = test::Spec(t_end, dt, "krash", gravity);
  s.masses.push_back(test::Mass("plane", kMass, {0, 0, -100}, {1500, kIyy, 3000}));
  s.initial.velocity = {V, 0, 0};
  s.initial.pitch_deg = theta / kDegToRad;
  s.aero.push_back(a);
  return s;
}

TEST_CASE("trimmed level flight holds: lift = weight, thrust = drag, no pitching moment (no sink in 0.5 s)",
          "[aero]") {
  const double V = 60, q = 0.5 * kRho * V * V;
  const double CL0 = 0.2, CLa = 5.0, CD0 = 0.03, CDa2 = 0.5, Cma = -1.2;
  // Thrust T along body x (a prescribed body-axis force) balances the
  // drag: T cos α = D, L + T sin α = W, solved for α by fixed point.
  double alpha = 0;
  for (int k = 0; k < 100; ++k) {
    const double D = q * kS * (CD0 + CDa2 * alpha * alpha);
    alpha = ((kMass * kG - D * std::tan(alpha)) / (q * kS) - CL0) / CLa;
  }
  const double D = q * kS * (CD0 + CDa2 * alpha * alpha);
  const double T = D / std::cos(alpha);
  AeroSpec a = Surface(CL0, CLa, CD0, CDa2, -Cma * alpha, Cma, -8.0);
  ModelSpec s = Flight(V, alpha, a, kG, 0.5, 1e-4);
  PrescribedSpec thrust;
  thrust.quantity = "force";
  thrust.axis = "x";
  thrust.frame = "body";
  thrust.table.points = {{0, T}, {1, T}};
  thrust.path = thrust.table.path = "/masses/0/prescribed/force";
  s.masses[0].prescribed.push_back(thrust);
  const Model m = Compile(s);
  Simulation sim(m);
  const Vec3 p0 = sim.state().y.p_W[0];
  double worst_a = 0;
  test::RunSteps(sim, [&](const Simulation& sm) { worst_a = std::max(worst_a, sm.state().f.a_W[0].norm()); });
  const Vec3 dp = sim.state().y.p_W[0] - p0;
  INFO("alpha " << alpha << " rad, thrust " << T << " N, largest |a| " << worst_a);
  CHECK(std::abs(dp.z()) < 1e-9);            // no sink (m)
  CHECK(dp.x() == Approx(V * 0.5).epsilon(1e-12));
  CHECK(worst_a < 1e-9 * kG);
  CHECK(std::abs(Euler321FromQuat(sim.state().y.q_WB[0]).y() - alpha) < 1e-12);
}

TEST_CASE("lift grows with V²: 10 % more speed than trim gives 0.21 g up", "[aero]") {
  const double V = 60, q = 0.5 * kRho * V * V;
  const double CL0 = 0.25, CLa = 5.0;
  const double alpha = (kMass * kG / (q * kS) - CL0) / CLa;  // trim at V, no drag
  const Model m = Compile(Flight(1.1 * V, alpha, Surface(CL0, CLa, 0, 0), kG, 0.01, 1e-4));
  Simulation sim(m);
  // At t = 0: lift 1.21 W up against W down.
  CHECK(sim.state().f.a_W[0].z() == Approx(-0.21 * kG).epsilon(1e-12));
  CHECK(std::abs(sim.state().f.a_W[0].x()) < 1e-9);
  // The accelerometer (specific force, body axes) reads the lift: 1.21 g.
  CHECK(sim.monitors().accel_B[0].norm() == Approx(1.21 * kG).epsilon(1e-12));
}

TEST_CASE("drag decelerates at q S CD0 / m, and v(t) = v0 / (1 + k v0 t) with k = rho S CD0 / 2m",
          "[aero][energy]") {
  const double V = 60, CD0 = 0.03;
  const double dt = GENERATE(1e-4, 2e-4);
  INFO("dt " << dt);
  const Model m = Compile(Flight(V, 0, Surface(0, 0, CD0, 0), 0, 0.5, dt));
  Simulation sim(m);
  const double q = 0.5 * kRho * V * V;
  CHECK(sim.state().f.a_W[0].x() == Approx(-q * kS * CD0 / kMass).epsilon(1e-13));
  test::RunSteps(sim, [](const Simulation&) {});
  const double k = kRho * kS * CD0 / (2 * kMass);
  const double t = sim.state().t;
  CHECK(sim.state().y.v_W[0].x() == Approx(V / (1 + k * V * t)).epsilon(1e-9));
  CHECK(sim.state().y.p_W[0].x() == Approx(std::log(1 + k * V * t) / k).epsilon(1e-9));
  // The drag's work is external work: E_TOT = KE - EW stays put.
  const EnergyTotals e = ComputeEnergy(m, sim.state());
  const double ke0 = 0.5 * kMass * V * V;
  CHECK(e.EW == Approx(e.KE - ke0).epsilon(1e-8));
  CHECK(std::abs(e.total - ke0) < 1e-9 * ke0);
}

TEST_CASE("a pitch-stable configuration returns to trim as the damped oscillator I θ'' = q S c (Cm0 + Cm_α θ + Cm_q θ' c / 2V)",
          "[aero]") {
  // No lift or drag: the c.g. flies straight at V, so α = θ exactly.
  const double V = 60, q = 0.5 * kRho * V * V;
  const double Cm0 = 0.01, Cma = -0.5, Cmq = -8.0;
  const double theta_trim = -Cm0 / Cma, dtheta0 = 0.05;
  const double K = -q * kS * kC * Cma;                        // N m / rad
  const double C = -0.25 * kRho * V * kS * kC * kC * Cmq;     // N m s / rad
  const double w0 = std::sqrt(K / kIyy), zeta = C / (2 * std::sqrt(K * kIyy));
  const double wd = w0 * std::sqrt(1 - zeta * zeta);
  auto theta = [&](double t) {
    return theta_trim + dtheta0 * std::exp(-zeta * w0 * t) *
                            (std::cos(wd * t) + zeta * w0 / wd * std::sin(wd * t));
  };
  const Model m = Compile(Flight(V, theta_trim + dtheta0, Surface(0, 0, 0, 0, Cm0, Cma, Cmq), 0, 5.0, 1e-3));
  Simulation sim(m);
  double worst = 0;
  test::RunSteps(sim, [&](const Simulation& sm) {
    const double th = Euler321FromQuat(sm.state().y.q_WB[0]).y();
    worst = std::max(worst, std::abs(th - theta(sm.state().t)));
  });
  INFO("w0 " << w0 << " rad/s, zeta " << zeta << ", largest error " << worst << " rad");
  REQUIRE(zeta > 0.2);
  CHECK(worst < 1e-6);  // 2e-5 of the perturbation
  const double th_end = Euler321FromQuat(sim.state().y.q_WB[0]).y();
  CHECK(std::abs(th_end - theta_trim) < 2e-3 * dtheta0);  // back at trim
}

TEST_CASE("an aerodynamic load is shared by fraction, with α from the first mass named", "[aero]") {
  ModelSpec s = test::Spec(0.001, 1e-4, "krash", 0);
  s.masses.push_back(test::Mass("wing", 300, {0, 0, -100}, {50, 50, 50}));
  s.masses.push_back(test::Mass("body", 900, {1, 0, -100}, {50, 50, 50}));
  s.initial.velocity = {50, 0, 0};
  s.initial.pitch_deg = 4;
  AeroSpec a = Surface(0.3, 5.0, 0.02, 0.4);
  a.at = {{"wing", 0.25}, {"body", 0.75}};
  s.aero.push_back(a);
  const Model m = Compile(s);
  Simulation sim(m);
  const double alpha = 4 * kDegToRad, q = 0.5 * kRho * 50 * 50;
  const double L = q * kS * (0.3 + 5.0 * alpha), D = q * kS * (0.02 + 0.4 * alpha * alpha);
  // Lift is normal to the flight path (up), drag along it (back).
  for (int i = 0; i < 2; ++i) {
    const double share = i == 0 ? 0.25 : 0.75;
    const Vec3 a_W = sim.state().f.a_W[i];
    INFO("mass " << m.mass_id[i]);
    CHECK(a_W.x() == Approx(-share * D / m.mass_m[i]).epsilon(1e-12));
    CHECK(a_W.z() == Approx(-share * L / m.mass_m[i]).epsilon(1e-12));
  }
}

TEST_CASE("bad aerodynamic surfaces are refused with the path of the value", "[aero][input]") {
  auto message = [](const ModelSpec& spec) {
    try {
      Compile(spec);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  ModelSpec s = Flight(60, 0, Surface(0.2, 5, 0.02, 0), kG, 0.01, 1e-4);
  s.aero[0].at = {{"plane", 0.6}};
  CHECK_THAT(message(s), Catch::Contains("test.json:/aero/at: the fractions must add up to 1, got 0.6"));
  s.aero[0].at = {{"nowhere", 1.0}};
  CHECK_THAT(message(s), Catch::Contains("test.json:/aero/at: unknown mass \"nowhere\""));
  s = Flight(60, 0, Surface(0.2, 5, 0.02, 0, 0.01), kG, 0.01, 1e-4);
  s.aero[0].reference_chord.reset();
  CHECK_THAT(message(s), Catch::Contains("test.json:/aero/reference_chord: missing reference_chord"));
  s = Flight(60, 0, Surface(0.2, 5, -0.02, 0), kG, 0.01, 1e-4);
  CHECK_THAT(message(s), Catch::Contains("test.json:/aero/CD0: must be >= 0"));
  s = Flight(60, 0, Surface(0.2, 5, 0.02, 0), kG, 0.01, 1e-4);
  s.aero[0].reference_area.reset();
  CHECK_THAT(message(s), Catch::Contains("test.json:/aero/reference_area: missing reference_area"));
}

}  // namespace
}  // namespace openkrash
