// The krash predictor-corrector against its own characteristic equation.
//
// For y' = λ y and z = λ Δt the scheme of docs/method.md is the recurrence
//   y_{n+1} = A y_n + B y_{n-1},  A = 0.8 (1 + z/2) + 2z (0.2 + 0.4 z),
//                                 B = 0.2 + 0.4 z,
// whose principal root ρ(z) ≈ e^z sets the amplitude: after N steps the
// oscillator energy is |ρ(iωΔt)|^(2N) of the start. That closed form is
// computed here independently of the engine and compared with a real run.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>

#include "engine/energy.h"
#include "test_models.h"

using namespace openkrash;
using namespace openkrash::test;

namespace {

double PredictedEnergyRatio(double wdt, int steps) {
  using C = std::complex<double>;
  const C z(0, wdt);
  const C A = 0.8 * (1.0 + z / 2.0) + 2.0 * z * (0.2 + 0.4 * z);
  const C B = 0.2 + 0.4 * z;
  const C disc = std::sqrt(A * A + 4.0 * B);
  C r1 = (A + disc) / 2.0, r2 = (A - disc) / 2.0;
  const C rho = std::abs(r1 - std::exp(z)) < std::abs(r2 - std::exp(z)) ? r1 : r2;
  return std::pow(std::abs(rho), 2.0 * steps);
}

// A mass on an axial beam to a fixed root: an undamped oscillator.
Model Oscillator(double wdt, int periods, const std::string& integ) {
  const double L = 1.0, m = 2.0;
  Section sec;
  const double k = sec.E * sec.A / L;
  const double w = std::sqrt(k / m);
  const double dt = wdt / w;
  const double T = 2 * kPi / w;
  ModelSpec s = Spec(periods * T, dt, integ);
  MassSpec root = Mass("root", 1, {0, 0, 0});
  root.fixed = true;
  s.masses.push_back(root);
  MassSpec tip = Mass("tip", m, {L, 0, 0}, {1, 1, 1});
  tip.velocity = Vec3Spec{1.0, 0, 0};
  s.masses.push_back(tip);
  s.beams.push_back(Beam("spring", "root", "tip", sec));
  s.run.t_end = std::round(periods * T / dt) * dt;
  return Compile(s);
}

}  // namespace

TEST_CASE("krash scheme loses oscillator energy as its characteristic root predicts "
          "(0.985 after 16 periods at w dt = 0.1)",
          "[integrator]") {
  for (double wdt : {0.1, 0.03, 0.01}) {
    const Model m = Oscillator(wdt, 16, "krash");
    Simulation sim(m);
    const double E0 = ComputeEnergy(m, sim.state()).KE;
    RunSteps(sim, [](Simulation&) {});
    const EnergyTotals e = ComputeEnergy(m, sim.state());
    const double ratio = (e.KE + e.SE) / E0;
    const double predicted = PredictedEnergyRatio(wdt, static_cast<int>(sim.state().step));
    INFO("w dt " << wdt << " ratio " << ratio << " predicted " << predicted);
    // The self-starting step leaves the parasitic root (|ρ2| ≈ 0.2) a
    // trace that is gone in a few steps, so the run follows |ρ1|^2N to
    // within a few 1e-5 of the loss (the trapezoid strain energy and
    // ½ m v² differ from the mode's norm by O((wdt)^3) within a period).
    CHECK(std::abs((1 - ratio) - (1 - predicted)) < 0.01 * (1 - predicted) + 1e-6);
    if (wdt == 0.1) CHECK(ratio == Approx(0.9835).epsilon(5e-4));  // docs/method.md: 0.984
    // The loss is the integrator's share of the balance: E_TOT drifts by it.
    CHECK((e.total - ComputeEnergy(m, Simulation(m).state()).total) / E0 ==
          Approx(ratio - 1).margin(1e-6));
  }
}

TEST_CASE("verlet holds oscillator energy to O((w dt)^2) with no secular loss", "[integrator]") {
  const Model m = Oscillator(0.1, 16, "verlet");
  Simulation sim(m);
  const double E0 = ComputeEnergy(m, sim.state()).KE;
  double worst = 0;
  RunSteps(sim, [&](Simulation& sm) {
    const EnergyTotals e = ComputeEnergy(m, sm.state());
    worst = std::max(worst, std::abs((e.KE + e.SE) / E0 - 1));
  });
  CHECK(worst < 0.1 * 0.1 / 4 * 1.2);  // shadow-energy bound (w dt)^2 / 4
}

TEST_CASE("krash is stable below w dt = 1.5 and diverges above it, and verlet's limit is 2",
          "[integrator]") {
  auto status = [](double wdt, const char* integ) {
    Model m = Oscillator(wdt, 40, integ);
    return RunSimulation(m, nullptr).status;
  };
  CHECK(status(1.4, "krash") == RunStatus::kFinished);
  CHECK(status(1.6, "krash") == RunStatus::kDiverged);
  CHECK(status(1.6, "verlet") == RunStatus::kFinished);
  CHECK(status(2.1, "verlet") == RunStatus::kDiverged);
}
