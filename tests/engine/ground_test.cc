// Ground contact (engine/ground.cc, docs/ground-contact.md) against closed forms.
//
// Every model is built as a ModelSpec in C++ (engine tests link only the
// engine) and compiled; each physics claim runs at two time steps
// (GENERATE) to show the result does not hinge on one dt. Conventions:
// ground x forward, z down, surface z = 0 (level) or z = -x tan β (slope),
// normal n = (sin β, 0, cos β) into the ground; pitch positive nose up.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "engine/compile.h"
#include "engine/diagnostics.h"
#include "engine/energy.h"
#include "engine/simulation.h"
#include "engine/spec.h"
#include "test_models.h"

namespace openkrash {
namespace {

constexpr double kG = 9.80665;
constexpr double kV = 6.096;  // 20 ft/s

// Terse builder: fills ModelSpec the way the loader would, JSON paths and all.
struct SpecBuilder {
  ModelSpec s;
  SpecBuilder(double dt, double t_end, double gravity) {
    s.file = "test.json";
    s.name = "ground test";
    s.gravity = gravity;
    s.run.dt = dt;
    s.run.output_dt = dt;
    s.run.t_end = t_end;
  }
  MassSpec& Mass(const std::string& id, double m, std::array<double, 3> I, Vec3Spec p) {
    MassSpec ms;
    ms.id = id;
    ms.mass = m;
    ms.inertia = I;
    ms.path = "/masses/" + std::to_string(s.masses.size());
    ms.position.xyz = p;
    ms.position.path = ms.path + "/position";
    s.masses.push_back(ms);
    return s.masses.back();
  }
  // A point-like block: inertia of a 0.2 m cube.
  MassSpec& Block(const std::string& id, double m, Vec3Spec p = {0, 0, -0.5}) {
    const double I = m * (0.04 + 0.04) / 12;
    return Mass(id, m, {I, I, I}, p);
  }
  SpringSpec& Spring(const std::string& id, const std::string& at, double length) {
    SpringSpec ss;
    ss.id = id;
    ss.at = at;
    ss.length = length;
    ss.path = "/springs/" + std::to_string(s.springs.size());
    s.springs.push_back(ss);
    return s.springs.back();
  }
  SpringSpec& Linear(const std::string& id, const std::string& at, double length, double k) {
    SpringSpec& ss = Spring(id, at, length);
    ss.stiffness = k;
    return ss;
  }
  CurveSpec& Curve(const std::string& id, const std::string& type) {
    CurveSpec c;
    c.id = id;
    c.type = type;
    c.path = "/curves/" + id;
    s.curves.push_back(c);
    return s.curves.back();
  }
};

// Runs to t, calling probe(sim) after every step. Fails the test on
// divergence or if the physics invariants break (test_models.h).
template <class Probe>
void RunTo(Simulation& sim, double t, Probe&& probe) {
  const double dt = sim.model().dt;
  test::BooksWatch books;
  while (sim.state().t < t - 0.5 * dt) {
    REQUIRE(sim.Step());
    books(sim);
    probe(sim);
  }
  INFO("FE fell by " << books.fe_fall << ", DE by " << books.de_fall);
  CHECK(books.ok());
}
void RunTo(Simulation& sim, double t) {
  RunTo(sim, t, [](const Simulation&) {});
}

// One mass dropped (height 0: tip touching) on a vertical spring, gravity
// as given: contact time (tip penetration back through zero, interpolated
// between steps), peak axial force and the separation velocity.
struct DropResult {
  double contact_time = -1, peak_force = 0, rebound_v = 0, max_crush = 0, perm_crush = 0;
};
DropResult Drop(const Model& model, double t_max, double length) {
  Simulation sim(model);
  DropResult r;
  double pen_prev = 0, t_prev = 0;
  test::BooksWatch books;
  while (sim.state().t < t_max && r.contact_time < 0) {
    REQUIRE(sim.Step());
    books(sim);
    CHECK(books.ok());
    const State& st = sim.state();
    const SpringState& sp = st.h.springs[0];
    const double pen = st.y.p_W[0].z() + length;  // level ground, axis n = z
    r.peak_force = std::max(r.peak_force, sp.force);
    r.max_crush = std::max(r.max_crush, sp.crush.d_max);
    r.perm_crush = sp.crush.d_perm;
    // Out of the ground once the tip rises above the permanent crush.
    if (pen_prev > sp.crush.d_perm && pen <= sp.crush.d_perm) {
      const double a = (pen_prev - sp.crush.d_perm) / (pen_prev - pen);
      r.contact_time = t_prev + a * (st.t - t_prev);
      r.rebound_v = -st.y.v_W[0].z();
    }
    pen_prev = pen;
    t_prev = st.t;
  }
  return r;
}

// --- linear spring -------------------------------------------------------

TEST_CASE("a mass dropped on a linear spring stays pi sqrt(m/k) in contact, peaks at "
          "v sqrt(km) and rebounds at v",
          "[ground]") {
  const double dt = GENERATE(1e-4, 2.5e-5);  // ω dt = 0.01 and 0.0025
  CAPTURE(dt);
  const double m = 100, k = 1e6, L = 0.3;
  SpecBuilder b(dt, 0.1, 0.0);  // gravity off: the textbook half-sine
  b.Block("block", m);
  b.Linear("pad", "block", L, k);
  b.s.initial.velocity = {0, 0, kV};
  b.s.initial.height = 0.0;
  const Model model = Compile(b.s);
  const DropResult r = Drop(model, 0.1, L);
  // 1 %: the brief's bound; the krash scheme's numerical damping over half a
  // period at ω dt <= 0.01 is ~1e-6 and the crossing is interpolated.
  CHECK(r.contact_time == Approx(kPi * std::sqrt(m / k)).epsilon(0.01));
  CHECK(r.peak_force == Approx(kV * std::sqrt(k * m)).epsilon(0.01));
  CHECK(r.rebound_v == Approx(kV).epsilon(0.01));
  CHECK(r.perm_crush == Approx(0.0).margin(1e-12));  // linear: no permanent set
}

// --- elastic-perfectly-plastic crush ---------------------------------------

TEST_CASE("an elastic-perfectly-plastic crush stops at (mv^2/2 + Fy^2/2k)/(Fy - mg) and "
          "keeps max crush - Fy/k",
          "[ground]") {
  const double dt = GENERATE(1e-4, 2.5e-5);  // ω dt = 0.014 and 0.0035
  const std::string form = GENERATE(std::string("elastic_plastic"), std::string("table"));
  CAPTURE(dt, form);
  const double m = 100, k = 2e6, Fy = 4e4, L = 0.3;
  SpecBuilder b(dt, 0.2, kG);
  b.Block("block", m);
  if (form == "table") {
    b.Curve("crush", "load_deflection").points = {{0, 0}, {Fy / k, Fy}, {0.5, Fy}};
  } else {
    b.Curve("crush", "elastic_plastic").params = {{"k", k}, {"Fy", Fy}};
  }
  b.Spring("pad", "block", L).crush = "crush";
  b.s.initial.velocity = {0, 0, kV};
  b.s.initial.height = 0.0;
  const Model model = Compile(b.s);
  const DropResult r = Drop(model, 0.2, L);
  const double d_max = (0.5 * m * kV * kV + Fy * Fy / (2 * k)) / (Fy - m * kG);  // 57.87 mm
  // 1 %: the brief's bound; the plateau is hit within one step (Δd = v dt
  // <= 0.6 mm against 58 mm).
  CHECK(r.max_crush == Approx(d_max).epsilon(0.01));
  CHECK(r.perm_crush == Approx(d_max - Fy / k).epsilon(0.01));
  // It separates where the load reaches zero, at the permanent crush, having
  // got back the elastic energy Fy²/2k less gravity's share over Fy/k.
  REQUIRE(r.contact_time > 0);
  CHECK(r.rebound_v == Approx(std::sqrt(Fy * (Fy - 2 * m * kG) / (k * m))).epsilon(0.01));
  CHECK(r.peak_force == Approx(Fy).epsilon(1e-9));
}

// --- friction on level ground and on a slope --------------------------------

// A 1 m x 0.6 m box on four feet (springs along the ground normal at the
// corners, 0.3 m below nothing but their own length), set parallel to the
// ground (pitched β on a slope β) and resting at the static crush, so the
// normal load is m g cos β from the start; bounce damped at ζ = 0.5. Four
// feet, not one: a body on a single contact below its c.g. rolls like a
// ball of radius L when friction spins it, which is not what these tests
// are about.
constexpr double kFeetK = 2.5e5;  // per foot; 1e6 N/m in all
SpecBuilder RestingBox(double dt, double t_end, double m, double mu, double slope_deg) {
  SpecBuilder b(dt, t_end, kG);
  b.Mass("box", m, {m * 0.36 / 12, m * 1.36 / 12, m * 1.0 / 12 + m * 0.36 / 12}, {0, 0, -0.5});
  int k = 0;
  for (double x : {0.5, -0.5}) {
    for (double y : {0.3, -0.3}) {
      SpringSpec& sp = b.Linear("foot" + std::to_string(k++), "box", 0.3, kFeetK);
      sp.offset = {x, y, 0};
      sp.damping = 2 * 0.5 * std::sqrt(kFeetK * m / 4);
    }
  }
  b.s.ground.friction = mu;
  b.s.ground.slope_deg = slope_deg;
  b.s.initial.pitch_deg = slope_deg;  // parallel to the surface z = -x tan β
  b.s.initial.height = -m * kG * std::cos(slope_deg * kDegToRad) / (4 * kFeetK);
  return b;
}

bool AllSticking(const Simulation& sim) {
  for (const SpringState& sp : sim.state().h.springs)
    if (!sp.sticking) return false;
  return true;
}

TEST_CASE("a box sliding on level ground stops in v^2/(2 mu g) and stays stopped", "[ground]") {
  const double dt = GENERATE(1e-4, 5e-5);
  CAPTURE(dt);
  const double m = 100, mu = 0.4, v = 5.0;
  SpecBuilder b = RestingBox(dt, 3.0, m, mu, 0);
  b.s.initial.velocity = {v, 0, 0};
  const Model model = Compile(b.s);
  Simulation sim(model);
  const double x0 = sim.state().y.p_W[0].x();
  const double t_stop = v / (mu * kG);  // 1.27 s
  RunTo(sim, t_stop + 0.5);
  const double x1 = sim.state().y.p_W[0].x() - x0;
  RunTo(sim, t_stop + 1.5);
  const double x2 = sim.state().y.p_W[0].x() - x0;
  // 1 %: the brief's bound; the stick springs add about μ m g / k = 0.4 mm.
  CHECK(x1 == Approx(v * v / (2 * mu * kG)).epsilon(0.01));  // 3.187 m
  // Stopped: not a micrometre more in the next second, and at rest.
  CHECK(std::abs(x2 - x1) < 1e-6);
  CHECK(sim.state().y.v_W[0].norm() < 1e-6);
  CHECK(AllSticking(sim));
}

TEST_CASE("a box on a slope below its friction angle holds without creeping", "[ground]") {
  const double dt = GENERATE(1e-4, 5e-5);
  CAPTURE(dt);
  const double m = 100, mu = 0.5, beta = 20;  // tan 20° = 0.364 < 0.5
  SpecBuilder b = RestingBox(dt, 2.0, m, mu, beta);
  const Model model = Compile(b.s);
  Simulation sim(model);
  const Vec3 p0 = sim.state().y.p_W[0];
  RunTo(sim, 0.5);
  const Vec3 p_half = sim.state().y.p_W[0];
  RunTo(sim, 1.0);
  const Vec3 p1 = sim.state().y.p_W[0];
  // The only motion allowed is the stick springs taking the downhill load,
  // m g sin β / (4 k_stick) = 0.34 mm (k_stick = k per foot), and the small
  // pitch of the feet taking the friction moment; settled within 0.1 s.
  const double stretch = m * kG * std::sin(beta * kDegToRad) / (4 * kFeetK);
  CAPTURE(stretch, (p1 - p0).norm());
  CHECK((p1 - p0).norm() < 2 * stretch);
  // No creep: once settled nothing moves (1 nm over half a second).
  CHECK((p1 - p_half).norm() < 1e-9);
  CHECK(sim.state().y.v_W[0].norm() < 1e-6);
  CHECK(AllSticking(sim));
}

TEST_CASE("a box on a slope above its friction angle slides at g (sin b - mu cos b)",
          "[ground]") {
  const double dt = GENERATE(1e-4, 5e-5);
  CAPTURE(dt);
  const double m = 100, mu = 0.3, beta = 30;  // tan 30° = 0.577 > 0.3
  SpecBuilder b = RestingBox(dt, 2.0, m, mu, beta);
  const Model model = Compile(b.s);
  Simulation sim(model);
  const double sb = std::sin(beta * kDegToRad), cb = std::cos(beta * kDegToRad);
  const Vec3 downhill(-cb, 0, sb);  // the surface z = -x tan β falls towards -x
  RunTo(sim, 0.5);
  const double v_a = sim.state().y.v_W[0].dot(downhill);
  RunTo(sim, 1.0);
  const double v_b = sim.state().y.v_W[0].dot(downhill);
  // 1 %: the brief's bound; sliding friction is exact Coulomb once slipping.
  CHECK((v_b - v_a) / 0.5 == Approx(kG * (sb - mu * cb)).epsilon(0.01));  // 2.355 m/s²
  for (const SpringState& sp : sim.state().h.springs) CHECK_FALSE(sp.sticking);
  // It stays on the surface: no velocity along the normal.
  const Vec3 n(sb, 0, cb);
  CHECK(std::abs(sim.state().y.v_W[0].dot(n)) < 1e-3);
}

// --- friction that never makes energy ----------------------------------------

// Tracks the largest |E_TOT - E_TOT(0)| step by step (RunTo itself checks
// that friction and damping work never fall).
struct Drift {
  double e0 = 0, worst = 0;
  explicit Drift(const Simulation& sim) { e0 = ComputeEnergy(sim.model(), sim.state()).total; }
  void operator()(const Simulation& sim) {
    worst = std::max(worst, std::abs(ComputeEnergy(sim.model(), sim.state()).total - e0));
  }
};

// One body (10 kg, inertia 1) on one contact along the ground normal from its
// c.g. (0.3 m, k 1e6, damping 2000, μ 0.5), sliding at 10 m/s.
SpecBuilder Slider(double dt, double t_end, double inertia) {
  SpecBuilder b(dt, t_end, kG);
  b.Mass("body", 10, {inertia, inertia, inertia}, {0, 0, -0.3});
  SpringSpec& sp = b.Linear("contact", "body", 0.3, 1e6);
  sp.damping = 2000;
  sp.friction = 0.5;
  b.s.ground.friction = 0.5;
  b.s.initial.velocity = {10, 0, 0};
  b.s.initial.height = 0.0;
  return b;
}

TEST_CASE("a body sliding on one contact is spun up by friction until it rolls at "
          "v0 m r^2 / (I + m r^2)",
          "[ground][friction][energy]") {
  // Friction at the contact r below the c.g. slows the c.g. and spins the
  // body; the slip of the body point at the contact falls to zero, and from
  // then on the body rolls. Angular momentum about the contact point is
  // conserved throughout (friction and the normal load pass through it), so
  // m v0 r = m v r + I v / r. The static crush mg/k shortens r by 0.1 mm.
  const double dt = GENERATE(1e-5, 2e-5);
  CAPTURE(dt);
  const double m = 10, I = 1, v0 = 10, r = 0.3 - m * kG / 1e6;
  const Model model = Compile(Slider(dt, 1.6, I).s);
  Simulation sim(model);
  Drift drift(sim);
  const double ke0 = ComputeEnergy(model, sim.state()).KE;
  RunTo(sim, 1.6, drift);
  const State& st = sim.state();
  const double v = st.y.v_W[0].x(), w = st.y.w_B[0].y();
  const double v_roll = v0 * m * r * r / (I + m * r * r);  // 4.735 m/s
  // 0.5 %: well inside the 2 % asked; the rolling speed is a conservation law.
  CHECK(v == Approx(v_roll).epsilon(0.005));
  // Rolling: the contact point's slip v + w r (w about +y, z down) is gone.
  CHECK(std::abs(v + w * r) < 1e-3 * v0);
  // The energy lost is friction's: FE = KE0 - KE (RunTo checked that FE
  // and DE never fell on the way).
  const EnergyTotals e = ComputeEnergy(model, st);
  CHECK(e.FE == Approx(ke0 - e.KE).epsilon(0.005));
  // The contact books its work exactly in its own kinematics (ground.cc);
  // the body's trapezoid differs by ½ h Σ (f1 - f0)·u over the steps where
  // the normal load builds up under fast slip, first order in h: 4.9e-6 of
  // KE0 at 1e-5 s, 1.4e-5 at 2e-5 s.
  CHECK(drift.worst < 2e-5 * ke0);
}

TEST_CASE("a block on one contact that cannot turn stops in v^2 / (2 mu g)",
          "[ground][friction][energy]") {
  const double dt = GENERATE(1e-5, 2e-5);
  CAPTURE(dt);
  const Model model = Compile(Slider(dt, 2.6, 1e9).s);
  Simulation sim(model);
  RunTo(sim, 2.6);
  const double d = sim.state().y.p_W[0].x();
  // 0.2 %: the stick spring lets the contact creep by μ N / k_stick = 49 µm.
  CHECK(d == Approx(100 / (2 * 0.5 * kG)).epsilon(0.002));  // 10.197 m
  CHECK(std::abs(sim.state().y.v_W[0].x()) < 1e-4);
}

namespace {

// A floor (100 kg) on two crush pads 0.6 m apart and a roof (40 kg) on a
// beam above it, dropped at 6 m/s on a 5-degree slope with friction 0.3,
// built in SI or in in-lbf-s, its start position shifted by dz.
Model SlopeDrop(bool imperial, double dz) {
  const double in = imperial ? 1 / 0.0254 : 1.0;                                    // length
  const double kg = imperial ? 1 / (0.45359237 * 9.80665 / 0.0254) : 1.0;          // mass
  const double N = imperial ? 1 / (0.45359237 * 9.80665) : 1.0;                     // force
  SpecBuilder b(1e-5, 0.06, imperial ? 9.80665 / 0.0254 : 9.80665);
  b.s.units = imperial ? "in-lbf-s" : "SI";
  b.Mass("floor", 100 * kg, {8 * kg * in * in, 8 * kg * in * in, 8 * kg * in * in},
         {0, 0, (-0.25 + dz) * in})
      .role = "floor";
  b.Mass("roof", 40 * kg, {2 * kg * in * in, 2 * kg * in * in, 2 * kg * in * in},
         {0.1 * in, 0, (-1.2 + dz) * in});
  b.Curve("pad", "load_deflection").points = {
      {0, 0}, {0.01 * in, 3e4 * N}, {0.05 * in, 2.5e4 * N}, {0.2 * in, 2.5e4 * N}};
  for (double y : {-0.3, 0.3}) {
    SpringSpec& sp = b.Spring(y < 0 ? "pad_L" : "pad_R", "floor", 0.25 * in);
    sp.crush = "pad";
    sp.offset = {0, y * in, 0};
    sp.damping = 1000 * N / in;
    sp.friction = 0.3;
  }
  BeamSpec beam;
  beam.id = "post", beam.from = "floor", beam.to = "roof", beam.path = "/beams/0";
  beam.stiffness = StiffnessSpec{2e7 * N / in, 2e6 * N / in, 2e6 * N / in, 1e4 * N * in,
                                 5e4 * N * in, 5e4 * N * in, "/beams/0/stiffness"};
  beam.damping_ratio = 0.05;
  b.s.beams.push_back(beam);
  b.s.ground.slope_deg = 5;
  b.s.ground.friction = 0.3;
  b.s.initial.velocity = {0, 0, 6 * in};
  return Compile(b.s);
}

struct SlopeResult {
  double floor_peak_g;
  Vec3 floor_p, roof_p, roof_v;
};
SlopeResult RunSlope(const Model& m, double length_unit) {
  Simulation sim(m);
  RunTo(sim, m.t_end);
  const State& st = sim.state();
  return {sim.monitors().peak_accel_g[0], st.y.p_W[0] * length_unit, st.y.p_W[1] * length_unit,
          st.y.v_W[1] * length_unit};
}

}  // namespace

TEST_CASE("friction on sloped ground gives the same answer in SI and in-lbf-s, and a 1e-13 m "
          "shift of the start changes nothing",
          "[ground][friction][units]") {
  // At first contact the stick spring is unstretched; the first friction
  // load follows the slip velocity. (It used to follow the direction of a
  // round-off stretch, which differs between unit systems and between
  // starts 1e-13 m apart: 46.8 g against 48.9 g.)
  // The tips start exactly on the level z = 0 line, that is 0 to 2.2 mm
  // above the 5-degree surface: contact begins within the first steps.
  const SlopeResult si = RunSlope(SlopeDrop(false, 0), 1.0);
  const SlopeResult us = RunSlope(SlopeDrop(true, 0), 0.0254);
  const SlopeResult shifted = RunSlope(SlopeDrop(false, 1e-13), 1.0);
  CAPTURE(si.floor_peak_g, us.floor_peak_g, shifted.floor_peak_g);
  REQUIRE(si.floor_peak_g > 5);
  // Same equations in scaled units: round-off, 1e-9.
  CHECK(us.floor_peak_g == Approx(si.floor_peak_g).epsilon(1e-9));
  CHECK((us.roof_p - si.roof_p).norm() < 1e-9 * si.roof_p.norm());
  CHECK((us.roof_v - si.roof_v).norm() < 1e-9 * si.roof_v.norm());
  CHECK(shifted.floor_peak_g == Approx(si.floor_peak_g).epsilon(1e-9));
  CHECK((shifted.roof_p - si.roof_p).norm() < 1e-9 * si.roof_p.norm());
}

// --- soft ground -----------------------------------------------------------

TEST_CASE("a spring on soft ground acts as k ks / (k + ks) in series", "[ground]") {
  const double dt = GENERATE(1e-4, 2.5e-5);
  const double ks = GENERATE(1e6, 3e6);
  CAPTURE(dt, ks);
  const double m = 100, k = 1e6, L = 0.3;
  SpecBuilder b(dt, 0.2, 0.0);
  b.Block("block", m);
  b.Linear("pad", "block", L, k);
  b.s.ground.stiffness = ks;
  b.s.initial.velocity = {0, 0, kV};
  b.s.initial.height = 0.0;
  const Model model = Compile(b.s);
  const DropResult r = Drop(model, 0.2, L);
  const double keff = k * ks / (k + ks);
  // 1 %: as for the rigid-ground drop; the series split is bisected to round-off.
  CHECK(r.contact_time == Approx(kPi * std::sqrt(m / keff)).epsilon(0.01));
  CHECK(r.peak_force == Approx(kV * std::sqrt(keff * m)).epsilon(0.01));
  CHECK(r.rebound_v == Approx(kV).epsilon(0.01));
}

// --- rotation from oblique contact ------------------------------------------

// A 4 m beam-like body (1000 kg) with springs at nose (x = +2) and tail (x = -2).
SpecBuilder BeamBody(double dt, double t_end, const std::string& direction, double length,
                     double k) {
  SpecBuilder b(dt, t_end, kG);
  b.Mass("body", 1000, {200, 1333, 1400}, {0, 0, -1});
  for (const auto& [id, x] : {std::pair{"nose", 2.0}, std::pair{"tail", -2.0}}) {
    SpringSpec& sp = b.Linear(id, "body", length, k);
    sp.offset = {x, 0, 0};
    sp.direction = direction;
  }
  return b;
}

TEST_CASE("a nose-down body hitting nose first is pitched nose up by the nose contact",
          "[ground]") {
  const double dt = GENERATE(1e-4, 2.5e-5);
  const std::string direction = GENERATE(std::string("z"), std::string("ground_normal"));
  CAPTURE(dt, direction);
  const double k = 2e6, Iyy = 1333;
  SpecBuilder b = BeamBody(dt, 0.2, direction, 0.3, k);
  b.s.initial.pitch_deg = -5;  // nose down: the nose tip is 0.35 m below the tail tip
  b.s.initial.velocity = {0, 0, kV};
  b.s.initial.height = 0.0;
  const Model model = Compile(b.s);
  Simulation sim(model);
  // Pitch moment of the nose spring about the c.g. (body y = ground y here:
  // pure pitch). Along body z at body x = +2 its arm is exactly 2; along the
  // ground normal it is the horizontal distance 2 cos θ.
  // A body-axis strut meets the ground where its axis does, and the ground
  // pushes N = f / cos θ along the normal there: arm 2 cos θ + s sin θ with
  // s = L - δ the strut's remaining length.
  auto moment = [&](const Simulation& s) {
    const double f = s.state().h.springs[0].force;
    const double th = Euler321FromQuat(s.state().y.q_WB[0]).y();
    if (direction == "z") {
      const double rest = 0.3 - s.state().h.springs[0].crush.d;
      return f / std::cos(th) * (2 * std::cos(th) + rest * std::sin(th));
    }
    return 2 * f * std::cos(th);
  };
  // Nose-only phase: until the tail touches or the nose leaves.
  double angular_impulse = 0;  // ∫ M dt by the trapezoid
  double m_prev = 0;
  bool nose_seen = false;
  while (true) {
    REQUIRE(sim.Step());
    const auto& sp = sim.state().h.springs;
    const double m_now = moment(sim);
    angular_impulse += 0.5 * (m_prev + m_now) * dt;
    m_prev = m_now;
    nose_seen = nose_seen || sp[0].in_contact;
    if (sp[1].in_contact || (nose_seen && !sp[0].in_contact) || sim.state().t > 0.2) break;
  }
  REQUIRE(nose_seen);
  REQUIRE(angular_impulse > 0);
  const double q = sim.state().y.w_B[0].y();  // body pitch rate, positive nose up
  CHECK(q > 0);
  // Magnitude: p = r = 0 leaves Euler's equation Iyy q̇ = M, so Iyy q =
  // ∫M dt. 1e-3: the trapezoid of committed loads against the integrator's
  // own quadrature of the same history.
  CHECK(Iyy * q == Approx(angular_impulse).epsilon(1e-3));
}

TEST_CASE("friction under the c.g. of a body sliding forward pitches it nose down and "
          "loads the nose by mu m g h / 2",
          "[ground]") {
  const double dt = GENERATE(1e-4, 5e-5);
  CAPTURE(dt);
  const double m = 1000, k = 1e6, mu = 0.3, L = 0.5;
  SpecBuilder b = BeamBody(dt, 1.0, "ground_normal", L, k);
  for (SpringSpec& sp : b.s.springs) sp.damping = 2 * 0.5 * std::sqrt(k * m / 2);
  b.s.ground.friction = mu;
  b.s.initial.height = -m * kG / (2 * k);  // resting at the static crush
  b.s.initial.velocity = {5, 0, 0};
  const Model model = Compile(b.s);
  Simulation sim(model);
  RunTo(sim, 0.02);
  CHECK(sim.state().y.w_B[0].y() < 0);  // pitching nose down
  RunTo(sim, 0.5);                      // still sliding (stops at 1.7 s), settled
  const auto& sp = sim.state().h.springs;
  CHECK(Euler321FromQuat(sim.state().y.q_WB[0]).y() < 0);  // pitch nose down
  // Moment balance about the c.g.: 2 (F_nose - F_tail) = μ (F_nose + F_tail) h,
  // h = L - static crush: the contact depth below the c.g.
  const double h = L - m * kG / (2 * k);
  // 2 %: the pitch (~2e-4 rad) and the residual bounce shift the arms slightly.
  CHECK(sp[0].force - sp[1].force == Approx(mu * m * kG * h / 2).epsilon(0.02));
  CHECK(sim.state().y.v_W[0].x() > 0);
}

// --- bad input -------------------------------------------------------------

bool HasPath(const InputError& e, const std::string& path) {
  for (const Diagnostic& d : e.diagnostics().items())
    if (d.path == path) return true;
  return false;
}

// Compiles and returns the error; fails the test when it compiles.
void ExpectErrorAt(const ModelSpec& spec, const std::string& path) {
  try {
    (void)Compile(spec);
    FAIL("compiled, expected an error at " << path);
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(HasPath(e, path));
  }
}

SpecBuilder GoodModel() {
  SpecBuilder b(1e-5, 0.01, kG);
  b.Block("block", 100);
  b.Curve("crush", "load_deflection").points = {{0, 0}, {0.02, 4e4}, {0.3, 4.4e4}};
  b.Spring("pad", "block", 0.3).crush = "crush";
  b.s.ground.friction = 0.3;
  return b;
}

TEST_CASE("the good model of the bad-input tests compiles", "[ground][input]") {
  CHECK_NOTHROW(Compile(GoodModel().s));
}

TEST_CASE("a spring on an unknown mass is reported at its /at", "[ground][input]") {
  SpecBuilder b = GoodModel();
  b.s.springs[0].at = "nobody";
  ExpectErrorAt(b.s, "/springs/0/at");
}

TEST_CASE("a crush curve whose deflection goes back is reported at that point",
          "[ground][input]") {
  SpecBuilder b = GoodModel();
  b.s.curves[0].points = {{0, 0}, {0.02, 4e4}, {0.01, 4.4e4}};
  ExpectErrorAt(b.s, "/curves/crush/points/2/0");
}

TEST_CASE("negative friction is reported, on a spring and on the ground", "[ground][input]") {
  SpecBuilder b = GoodModel();
  b.s.springs[0].friction = -0.1;
  ExpectErrorAt(b.s, "/springs/0/friction");
  SpecBuilder g = GoodModel();
  g.s.ground.friction = -0.1;
  ExpectErrorAt(g.s, "/ground/friction");
}

TEST_CASE("a ground slope below 0 or at or above 90 degrees is reported at /ground/slope_deg",
          "[ground][input]") {
  const double slope = GENERATE(-5.0, 90.0, 120.0);
  CAPTURE(slope);
  SpecBuilder b = GoodModel();
  b.s.ground.slope_deg = slope;
  ExpectErrorAt(b.s, "/ground/slope_deg");
}

}  // namespace
}  // namespace openkrash
