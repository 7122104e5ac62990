// Linear beams: frequencies, static deflection, end fixity, energy.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "engine/beam.h"
#include "engine/energy.h"
#include "test_models.h"

using namespace openkrash;
using namespace openkrash::test;

namespace {

// Period from successive upward zero crossings of a signal, each crossing
// time interpolated linearly between the samples around it.
struct PeriodMeter {
  double last = 0, t_prev = 0, t_last_cross = -1, period_sum = 0;
  int n = 0;
  bool first = true;
  void Add(double t, double v) {
    if (!first && last < 0 && v >= 0) {
      const double tc = t_prev + (t - t_prev) * (-last / (v - last));
      if (t_last_cross >= 0) {
        period_sum += tc - t_last_cross;
        ++n;
      }
      t_last_cross = tc;
    }
    last = v;
    t_prev = t;
    first = false;
  }
  double Period() const { return n ? period_sum / n : 0; }
};

}  // namespace

TEST_CASE("two masses on an axial beam oscillate at w^2 = k (m1 + m2) / (m1 m2)", "[beam]") {
  const double m1 = 1.0, m2 = 3.0, L = 0.5;
  Section sec;  // EA = 7.1e6 N
  const double k = sec.E * sec.A / L;
  const double w = std::sqrt(k * (m1 + m2) / (m1 * m2));
  const double T = 2 * kPi / w;
  for (const char* integ : {"krash", "verlet"}) {
    double err_prev = 1;
    for (int per : {100, 200}) {
      const double dt = T / per;
      ModelSpec s = Spec(20 * T, dt, integ);
      MassSpec a = Mass("a", m1, {0, 0, 0}, {1e-2, 1e-2, 1e-2});
      MassSpec b = Mass("b", m2, {L, 0, 0}, {1e-2, 1e-2, 1e-2});
      a.velocity = Vec3Spec{-0.3, 0, 0};
      b.velocity = Vec3Spec{0.1, 0, 0};  // zero momentum
      s.masses = {a, b};
      s.beams.push_back(Beam("bar", "a", "b", sec));
      const Model m = Compile(s);
      Simulation sim(m);
      PeriodMeter pm;
      RunSteps(sim, [&](Simulation& sm) {
        const auto& st = sm.state();
        pm.Add(st.t, st.y.p_W[1].x() - st.y.p_W[0].x() - L);
      });
      // Interpolated crossings: the error is the schemes' phase error,
      // O((w dt)^2) ~ 1e-3 at T/100, falling ~4x when dt halves.
      const double err = std::abs(pm.Period() - T) / T;
      INFO(integ << " dt = T/" << per << " period " << pm.Period() << " vs " << T);
      CHECK(err < 2e-3);
      CHECK(err <= err_prev * 0.5);
      err_prev = err;
    }
  }
}

TEST_CASE("torsion of a beam oscillates at w = sqrt(GJ / (L I_xx))", "[beam]") {
  const double L = 1.0, Ixx = 0.02;
  Section sec;
  const double kt = sec.G * sec.J / L;
  const double w = std::sqrt(kt / Ixx);
  const double T = 2 * kPi / w;
  for (int per : {100, 200}) {
    ModelSpec s = Spec(10 * T, T / per, "krash");
    MassSpec a = Mass("root", 1, {0, 0, 0});
    a.fixed = true;
    s.masses.push_back(a);
    s.masses.push_back(Mass("tip", 1.0, {L, 0, 0}, {Ixx, 1.0, 1.0}));
    s.initial.angular_velocity = {0.1, 0, 0};
    s.beams.push_back(Beam("shaft", "root", "tip", sec));
    const Model m = Compile(s);
    Simulation sim(m);
    PeriodMeter pm;
    RunSteps(sim, [&](Simulation& sm) { pm.Add(sm.state().t, sm.state().y.w_B[1].x()); });
    INFO("period " << pm.Period() << " vs " << T);
    // Phase error of the scheme, O((w dt)^2): 2e-3 at T/100, 5e-4 at T/200.
    CHECK(std::abs(pm.Period() - T) / T < (per == 100 ? 2e-3 : 5e-4));
  }
}

// A cantilever loaded by gravity on a tip mass, damped to rest.
static Simulation* SettleCantilever(const std::string& ends, double dt, Model* model_out,
                                    double Asz) {
  const double L = 1.0;
  ModelSpec s = Spec(3.0, dt, "krash", 9.80665);
  MassSpec root = Mass("root", 1, {0, 0, 0});
  root.fixed = true;
  s.masses.push_back(root);
  s.masses.push_back(Mass("tip", 1.0, {L, 0, 0}, {0.01, 0.01, 0.01}));
  Section sec;
  sec.Iy = 1e-8;
  sec.Asz = Asz;
  sec.Asy = Asz;
  s.beams.push_back(Beam("arm", "root", "tip", sec, ends, 0.5));
  *model_out = Compile(s);
  auto* sim = new Simulation(*model_out);
  RunSteps(*sim, [](Simulation&) {});
  return sim;
}

TEST_CASE("a cantilever deflects P L^3 / 3EI + P L / (G As) under a tip load and rotates "
          "P L^2 / 2EI",
          "[beam]") {
  const double P = 9.80665, L = 1.0, E = 7.1e10, G = 2.7e10, I = 1e-8, As = 1e-6;
  const double bending = P * L * L * L / (3 * E * I);
  const double shear = P * L / (G * As);  // 7 % of the bending term here
  for (double dt : {1e-4, 5e-5}) {
    Model m;
    std::unique_ptr<Simulation> sim(SettleCantilever("fixed-fixed", dt, &m, As));
    const double w = sim->state().y.p_W[1].z();
    const auto d = BeamDeflections(GetBeamHistory(m, sim->state().h, 0).q, L);
    INFO("tip " << w << " expected " << bending + shear);
    // Static: geometric nonlinearity (w/L ~ 5e-3) and residual motion
    // after 3 s at ζ = 0.5 are below 0.2 %.
    CHECK(w == Approx(bending + shear).epsilon(2e-3));
    CHECK(d[2] == Approx(bending + shear).epsilon(2e-3));
    // Tip slope: bending only (shear adds no rotation at a free end).
    const double rot = -Euler321FromQuat(sim->state().y.q_WB[1]).y();
    CHECK(rot == Approx(P * L * L / (2 * E * I)).epsilon(3e-3));
    CHECK(w > bending * 1.05);  // the shear term is really there
  }
}

TEST_CASE("a pinned end carries no end moment", "[beam]") {
  Model m;
  std::unique_ptr<Simulation> sim(SettleCantilever("fixed-pinned", 1e-4, &m, 0));
  const auto& g = sim->workspace().beam_g_total[0];
  // End j pinned: zero moment there; the root carries P L.
  CHECK(std::abs(g[5]) < 1e-9);
  CHECK(std::abs(g[6]) < 1e-9);
  CHECK(std::abs(g[2]) == Approx(9.80665).epsilon(5e-3));

  // Pinned-pinned: no bending stiffness at all, so the tip falls freely
  // (rotation about the root costs nothing) and both end moments stay 0.
  ModelSpec s = Spec(0.05, 1e-4, "krash", 9.80665);
  MassSpec root = Mass("root", 1, {0, 0, 0});
  root.fixed = true;
  s.masses.push_back(root);
  s.masses.push_back(Mass("tip", 1.0, {1, 0, 0}));
  s.beams.push_back(Beam("link", "root", "tip", Section{}, "pinned-pinned"));
  const Model m2 = Compile(s);
  Simulation sim2(m2);
  double mmax = 0;
  RunSteps(sim2, [&](Simulation& sm) {
    const auto& gg = sm.workspace().beam_g_total[0];
    for (int k : {2, 3, 5, 6}) mmax = std::max(mmax, std::abs(gg[k]));
  });
  CHECK(mmax < 1e-9);
  // Free pendulum start: z ≈ g t^2 / 2 at small angles.
  CHECK(sim2.state().y.p_W[1].z() == Approx(0.5 * 9.80665 * 0.05 * 0.05).epsilon(2e-2));
}

TEST_CASE("an undamped linear frame holds its energy with both integrators", "[beam][energy]") {
  for (const char* integ : {"krash", "verlet"}) {
    ModelSpec s = Spec(0.2, 2e-5, integ, 9.80665);
    s.masses.push_back(Mass("a", 2, {0, 0, 0}, {0.05, 0.05, 0.05}));
    s.masses.push_back(Mass("b", 3, {0.6, 0, 0}, {0.05, 0.06, 0.07}));
    s.masses.push_back(Mass("c", 1.5, {0.3, 0.5, -0.2}, {0.04, 0.05, 0.06}));
    s.masses.push_back(Mass("d", 2.5, {0.3, 0.2, 0.5}, {0.05, 0.05, 0.05}));
    Section sec;
    sec.A = 2e-5;
    sec.Iy = 2e-9;
    sec.Iz = 3e-9;
    sec.J = 4e-9;
    s.beams = {Beam("ab", "a", "b", sec), Beam("bc", "b", "c", sec), Beam("ca", "c", "a", sec),
               Beam("ad", "a", "d", sec), Beam("bd", "b", "d", sec)};
    s.masses[0].velocity = Vec3Spec{0.2, -0.1, 0.3};
    s.masses[2].velocity = Vec3Spec{-0.3, 0.2, 0.1};
    s.initial.angular_velocity = {0.5, -0.3, 0.8};
    const Model m = Compile(s);
    INFO(integ << " w_max dt = " << m.omega_max * m.dt);
    Simulation sim(m);
    const double E0 = ComputeEnergy(m, sim.state()).total;
    const double KE0 = ComputeEnergy(m, sim.state()).KE;
    double worst = 0;
    RunSteps(sim, [&](Simulation& sm) {
      worst = std::max(worst, std::abs(ComputeEnergy(m, sm.state()).total - E0));
    });
    // Stiffest mode at w dt ~ 0.1 (Gershgorin bound above it): verlet's
    // O((w dt)^2) oscillation and krash's numerical damping of the high
    // modes stay below 2 % of the kinetic energy put in.
    CHECK(worst / KE0 < 2e-2);
    CHECK(sim.state().status == RunStatus::kRunning);
  }
}

namespace {

// SI or in-lbf-s: what one SI unit of each quantity is in the model's
// units, and a model of the right units, gravity on, with a fixed root mass.
struct UnitScales {
  bool imperial;
  double m_to, kg_to, N_to, Pa_to;
  explicit UnitScales(bool imp)
      : imperial(imp),
        m_to(imp ? 1 / 0.0254 : 1.0),                          // length
        kg_to(imp ? 1 / (0.45359237 * 9.80665 / 0.0254) : 1.0),  // mass
        N_to(imp ? 1 / (0.45359237 * 9.80665) : 1.0),            // force
        Pa_to(N_to / (m_to * m_to)) {}
  double kgm2() const { return kg_to * m_to * m_to; }
  ModelSpec RootedSpec(double t_end, double dt) const {
    ModelSpec s = Spec(t_end, dt, "krash", imperial ? 9.80665 / 0.0254 : 9.80665);
    s.units = imperial ? "in-lbf-s" : "SI";
    MassSpec root = Mass("root", 1 * kg_to, {0, 0, 0});
    root.fixed = true;
    s.masses.push_back(root);
    return s;
  }
  Section Scaled(Section sec) const {
    sec.E *= Pa_to;
    sec.G *= Pa_to;
    sec.A *= m_to * m_to;
    sec.Iy *= std::pow(m_to, 4);
    sec.Iz *= std::pow(m_to, 4);
    sec.J *= std::pow(m_to, 4);
    return sec;
  }
};

}  // namespace

TEST_CASE("the same cantilever in SI and in-lbf-s gives the same physical answer", "[units]") {
  auto build = [](bool imperial) {
    const UnitScales u(imperial);
    const double m_to = u.m_to, kg_to = u.kg_to, kgm2 = u.kgm2();
    ModelSpec s = u.RootedSpec(0.05, 2e-5);
    s.masses.push_back(Mass("tip", 2 * kg_to, {0.8 * m_to, 0, 0}, {0.01 * kgm2, 0.01 * kgm2, 0.01 * kgm2}));
    const Section sec = u.Scaled(Section{});
    s.beams.push_back(Beam("arm", "root", "tip", sec, "fixed-fixed", 0.05));
    s.initial.velocity = {0, 0.3 * m_to, 0};
    return Compile(s);
  };
  const Model si = build(false), us = build(true);
  Simulation a(si), b(us);
  RunSteps(a, [](Simulation&) {});
  RunSteps(b, [](Simulation&) {});
  const Vec3 pa = a.state().y.p_W[1];
  const Vec3 pb = b.state().y.p_W[1] * 0.0254;
  // Same equations in scaled units: equal to round-off.
  CHECK((pa - pb).norm() < 1e-9 * pa.norm());
  CHECK(si.dt_stable == Approx(us.dt_stable).epsilon(1e-9));
}

TEST_CASE("the stable step estimate bounds the axial frequency of two masses", "[beam]") {
  ModelSpec s = Spec(0.01, 1e-6);
  s.masses.push_back(Mass("a", 1, {0, 0, 0}, {1, 1, 1}));
  s.masses.push_back(Mass("b", 1, {1, 0, 0}, {1, 1, 1}));
  Section sec;
  sec.Iy = sec.Iz = sec.J = 1e-14;  // axial dominates
  s.beams.push_back(Beam("bar", "a", "b", sec));
  const Model m = Compile(s);
  const double w = std::sqrt(2 * sec.E * sec.A / 1.0);
  CHECK(m.omega_max >= w * 0.999);
  CHECK(m.omega_max <= w * 1.01);
  CHECK(m.dt_stable == Approx(1.5 / m.omega_max));
  CHECK(m.stiffest == "beam \"bar\"");
}

TEST_CASE("a run above the stable step stops as diverged, naming a mass and the likely cause",
          "[integrator]") {
  ModelSpec s = Spec(0.5, 1e-3);
  s.masses.push_back(Mass("a", 1, {0, 0, 0}, {1, 1, 1}));
  s.masses.push_back(Mass("b", 1, {1, 0, 0}, {1, 1, 1}));
  s.masses[1].velocity = Vec3Spec{0.1, 0, 0};
  Section sec;
  s.beams.push_back(Beam("bar", "a", "b", sec));
  const Model m = Compile(s);
  REQUIRE(m.dt > m.dt_stable);
  REQUIRE_FALSE(m.warnings.empty());
  const RunSummary r = RunSimulation(m, nullptr);
  CHECK(r.status == RunStatus::kDiverged);
  CHECK(r.t_reached < 0.5);
  CHECK(r.message.find("mass \"") != std::string::npos);
  CHECK(r.message.find("stable estimate") != std::string::npos);
  for (const auto& m : r.metrics)
    if (m.name != "first_rupture_t") CHECK(std::isfinite(m.value));
}

TEST_CASE("a beam with axial stiffness only oscillates at sqrt(k/m) and stays finite",
          "[beam]") {
  // All bending and torsion stiffnesses zero: the bending blocks have
  // nothing to condense (this used to give 0/0 and a NaN at the first step).
  const double k = 1e6, m = 1;
  ModelSpec s = Spec(0.02, 1e-5);
  MassSpec a = Mass("a", 1, {0, 0, 0});
  a.fixed = true;
  s.masses.push_back(a);
  s.masses.push_back(Mass("b", m, {1, 0, 0}));
  for (const char* ends : {"fixed-fixed", "pinned-fixed", "fixed-pinned"}) {
    CAPTURE(ends);
    ModelSpec t = s;
    BeamSpec b;
    b.id = "ab", b.from = "a", b.to = "b", b.ends = ends, b.path = "/beams/0";
    b.stiffness = StiffnessSpec{k, 0, 0, 0, 0, 0, "/beams/0/stiffness"};
    t.beams.push_back(b);
    t.initial.velocity = {0.1, 0, 0};
    const Model model = Compile(t);
    CHECK(model.dt_stable == Approx(1.5 / std::sqrt(k / m)));
    Simulation sim(model);
    double x_max = 0;
    RunSteps(sim, [&](Simulation& x) { x_max = std::max(x_max, x.state().y.p_W[1].x() - 1); });
    REQUIRE(sim.state().status != RunStatus::kDiverged);
    // Amplitude v / w: 1e-4 m; the krash scheme's damping at w dt = 0.01 is
    // 2e-6 per period, far below the 1e-3 asked.
    CHECK(x_max == Approx(0.1 / std::sqrt(k / m)).epsilon(1e-3));
  }
}

// The hinge update (beam.cc TangentBlock) releases hinged ends from the
// block already condensed for the end fixity (that block is all the model
// stores). That is only right if condensing twice equals condensing the
// fixed-fixed block once for both releases, bit for bit: checked for every
// combination of end fixity and hinges on random positive-definite blocks,
// against the formula written out here.
TEST_CASE("condensing a condensed bending block for hinges equals one condensation",
          "[beam]") {
  auto direct = [](const std::array<double, 3>& k, bool pi, bool pj) -> std::array<double, 3> {
    if (pi && pj) return {0, 0, 0};
    if (pj) return {k[0] - k[1] * k[1] / k[2], 0, 0};
    if (pi) return {0, 0, k[2] - k[1] * k[1] / k[0]};
    return k;
  };
  auto fix = [](bool pinned) { return pinned ? EndFixity::kPinned : EndFixity::kFixed; };
  uint64_t seed = 12345;
  auto uniform = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  int cases = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // A PSD block: a = 4EI/L-like, b = 2EI/L-like with |b| < sqrt(a c).
    const double a = 1 + 1e6 * uniform(), c = 1 + 1e6 * uniform();
    const double b = (2 * uniform() - 1) * 0.99 * std::sqrt(a * c);
    const std::array<double, 3> k{a, b, c};
    for (int mask = 0; mask < 16; ++mask) {
      const bool fi = mask & 1, fj = mask & 2, hi = mask & 4, hj = mask & 8;
      const auto fixed = CondenseBendingBlock(k, {fix(fi), fix(fj)});
      const auto twice = CondenseBendingBlock(fixed, {fix(hi), fix(hj)});
      const auto once = direct(k, fi || hi, fj || hj);
      for (int e = 0; e < 3; ++e) {
        INFO("trial " << trial << " mask " << mask << " entry " << e);
        CHECK(std::memcmp(&twice[e], &once[e], sizeof(double)) == 0);
      }
      ++cases;
    }
  }
  CHECK(cases == 3200);
}

TEST_CASE("a beam's constants are stored once, condensed for its end fixity", "[beam]") {
  auto compile = [](const std::string& ends) {
    ModelSpec s = Spec(0.01, 1e-4);
    MassSpec root = Mass("root", 1, {0, 0, 0});
    root.fixed = true;
    s.masses.push_back(root);
    s.masses.push_back(Mass("tip", 1.0, {1, 0, 0}));
    s.beams.push_back(Beam("link", "root", "tip", Section{}, ends));
    return Compile(s);
  };
  const Model ff = compile("fixed-fixed"), fp = compile("fixed-pinned");
  const BeamConstants a = GetBeamConstants(ff, 0), b = GetBeamConstants(fp, 0);
  CHECK(a.L0 == 1.0);
  CHECK(b.L0 == 1.0);
  CHECK(b.ka == a.ka);
  CHECK(b.kt == a.kt);
  CHECK(b.ky[0] == a.ky[0] - a.ky[1] * a.ky[1] / a.ky[2]);
  CHECK(b.ky[1] == 0);
  CHECK(b.ky[2] == 0);
  double K[49];
  BeamStiffnessMatrix(fp, 0, K);
  CHECK(K[2 * 7 + 2] == b.ky[0]);
  CHECK(K[5 * 7 + 5] == 0);
  CHECK(K[0] == b.ka);
}

// The nonlinear beam pass (KR curves, hinges) in two unit systems: four
// cantilevers (one full block of the lane pass) swung hard enough that
// their KR curves soften and hinges form, in SI and in in-lbf-s. A KR
// table's deflection axis is a length for z and an angle for ry, so each
// direction gets its own table, scaled as its direction is. z goes
// nonlinear first and governs the (z, θy) block, so it is z's table and
// the hinge moments that shape the answer: the test fails with z's table
// or the hinge moments left unscaled (checked).
TEST_CASE("KR beams with hinges in SI and in-lbf-s give the same physical answer",
          "[units][nonlinear]") {
  auto build = [](bool imperial) {
    const UnitScales u(imperial);
    const double m_to = u.m_to, kg_to = u.kg_to, N_to = u.N_to, kgm2 = u.kgm2();
    ModelSpec s = u.RootedSpec(0.03, 1e-5);
    s.curves.push_back({"kr_z", "kr", {{0.0, 1.0}, {2e-4 * m_to, 1.0}, {2e-3 * m_to, 0.3}}, {}, "", "", "/curves/kr_z"});
    s.curves.push_back({"kr_ry", "kr", {{0.0, 1.0}, {2e-4, 1.0}, {2e-3, 0.3}}, {}, "", "", "/curves/kr_ry"});
    const Section sec = u.Scaled(Section{});
    for (int i = 0; i < 4; ++i) {
      const std::string tip = "tip" + std::to_string(i);
      s.masses.push_back(Mass(tip, (1.5 + 0.2 * i) * kg_to, {0.8 * m_to, 0.3 * i * m_to, 0},
                              {0.01 * kgm2, 0.01 * kgm2, 0.01 * kgm2}));
      BeamSpec b = Beam("arm" + std::to_string(i), "root", tip, sec, "fixed-fixed", 0.05);
      b.kr = {{"z", "kr_z"}, {"ry", "kr_ry"}};
      b.hinges.push_back({"i", "y", (30.0 + 5 * i) * N_to * m_to, b.path + "/hinges/0"});
      s.beams.push_back(b);
    }
    s.initial.velocity = {0, 0, 2.0 * m_to};
    return Compile(s);
  };
  const Model si = build(false), us = build(true);
  REQUIRE(si.beam_nl_blocks.size() == 1);
  REQUIRE(si.beam_nl_blocks[0].n == 4);
  Simulation a(si), b(us);
  double kr_min = 1;
  bool hinged = false;
  RunSteps(a, [&](Simulation& sm) {
    for (int k = 0; k < 4; ++k) {
      kr_min = std::min(kr_min, sm.workspace().beam_kr[k][2]);
      hinged = hinged || sm.state().h.beams_nl[k].hinge[0][0];
    }
  });
  RunSteps(b, [](Simulation&) {});
  // The run is nonlinear: a curve softened and a hinge formed.
  CHECK(kr_min < 0.5);
  CHECK(hinged);
  for (int i = 1; i <= 4; ++i) {
    const Vec3 pa = a.state().y.p_W[i];
    const Vec3 pb = b.state().y.p_W[i] * 0.0254;
    INFO("tip " << i);
    // Same equations in scaled units: equal to round-off (the scalings are
    // not powers of two, so each operation rounds differently; 1e-9 of the
    // position leaves room for ~3,000 steps of it).
    CHECK((pa - pb).norm() < 1e-9 * pa.norm());
  }
  const double se_si = GetBeamHistory(si, a.state().h, 0).strain_work;
  const double se_us = GetBeamHistory(us, b.state().h, 0).strain_work * 0.45359237 * 9.80665 * 0.0254;
  CHECK(se_si == Approx(se_us).epsilon(1e-8));
}
