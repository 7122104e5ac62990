// Oleo-pneumatic strut and tire (engine/gear.cc, docs/gear-and-aero.md)
// against the formulas and against an independent integration.
//
// The reference for a drop is a fourth-order Runge-Kutta integration of the
// strut written out here from the formulas of docs/gear-and-aero.md (gas
// spring, orifice, regularised seal friction, stop, tire), at a step of
// 1 µs: it shares no code with the engine. Max stroke and peak load agree
// within 1 % (the tolerance); in practice they agree to about
// 1e-4, the engine's own O(Δt) start-up and contact-detection error.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "engine/compile.h"
#include "engine/diagnostics.h"
#include "engine/energy.h"
#include "engine/gear.h"
#include "engine/simulation.h"
#include "engine/spec.h"

namespace openkrash {
namespace {

constexpr double kG = 9.80665;

// The strut of these tests: a 113 mm bore, 0.3 m stroke, 1.5 MPa absolute
// fully extended (14 kN preload), a 1000 kg mass dropped at 3 m/s.
struct Strut {
  double A = 0.01, p0 = 1.5e6, V0 = 0.004, n = 1.1, p_atm = 101325, S = 0.3;
  double rho = 850, Ah = 0.01, cd = 0.7, Ao = 7e-4, Fs = 500, vs = 1e-3;
  double k_stop = 0;               // 0: the engine's default
  std::vector<std::array<double, 2>> pin;  // metering pin, empty: constant Ao
  double k_tire = 0;               // 0: rigid wheel

  double Area(double s) const {
    if (pin.empty()) return Ao;
    if (s <= pin.front()[0]) return pin.front()[1];
    for (size_t k = 1; k < pin.size(); ++k)
      if (s <= pin[k][0]) {
        const double u = (s - pin[k - 1][0]) / (pin[k][0] - pin[k - 1][0]);
        return pin[k - 1][1] + u * (pin[k][1] - pin[k - 1][1]);
      }
    return pin.back()[1];
  }
  double Gas(double s) const {
    const double sc = std::min(std::max(s, 0.0), S);
    return A * (p0 * std::pow(V0 / (V0 - A * sc), n) - p_atm);
  }
  double Stop(double s, double k) const { return s > S ? k * (s - S) : 0.0; }
  double Damp(double s, double r) const {
    const double ca = cd * Area(s);
    return 0.5 * rho * Ah * Ah * Ah / (ca * ca) * r * std::abs(r) + Fs * r / std::sqrt(r * r + vs * vs);
  }
  double Load(double s, double r, double k) const { return Gas(s) + Stop(s, k) + Damp(s, r); }
};

ModelSpec DropSpec(const Strut& st, double dt, double v0, double t_end, double mass = 1000) {
  ModelSpec s;
  s.file = "gear_test.json";
  s.name = "strut drop";
  s.gravity = kG;
  s.run.dt = dt;
  s.run.output_dt = dt;
  s.run.t_end = t_end;
  s.initial.velocity = {0, 0, v0};
  s.initial.height = 0.0;
  MassSpec m;
  m.id = "body";
  m.mass = mass;
  m.inertia = {100, 100, 100};
  m.path = "/masses/0";
  m.position.xyz = {0, 0, -1.0};
  m.position.path = "/masses/0/position";
  s.masses.push_back(m);
  SpringSpec g;
  g.id = "gear";
  g.at = "body";
  g.length = 0.8;
  g.type = "oleo";
  g.path = "/springs/0";
  OleoSpec o;
  o.piston_area = st.A, o.p0 = st.p0, o.v0 = st.V0, o.n = st.n, o.stroke = st.S;
  o.p_atm = st.p_atm, o.oil_density = st.rho, o.hydraulic_area = st.Ah;
  o.seal_friction = st.Fs, o.seal_velocity = st.vs;
  if (st.k_stop > 0) o.stop_stiffness = st.k_stop;
  o.has_orifice = true;
  o.orifice_path = "/springs/0/orifice";
  o.cd = st.cd;
  if (st.pin.empty()) o.orifice_area = st.Ao;
  else o.metering_pin = st.pin;
  if (st.k_tire > 0) {
    o.has_tire = true;
    o.tire_path = "/springs/0/tire";
    o.tire_stiffness = st.k_tire;
  }
  g.oleo = o;
  s.springs.push_back(g);
  return s;
}

struct Peaks {
  double max_stroke = 0, peak_force = 0, t_peak = 0;
};

// Reference: RK4 at 1 µs on (x, v) for a rigid wheel, (x, v, s) with a
// tire; x is the penetration (the mass's drop since touchdown). With a
// tire the stroke rate r solves F_tire(x - s) = F_strut(s, r) (bisection:
// the strut load rises with r), held at 0 on the extension stop.
Peaks Reference(const Strut& st, double v0, double t_end, double k_stop, double mass = 1000) {
  const double h = 1e-6;
  auto rate = [&](double x, double s) {
    const double ft = st.k_tire * std::max(0.0, x - s);
    if (s <= 0 && ft <= st.Load(0, 0, k_stop)) return 0.0;
    double lo = -100, hi = 100;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (st.Load(s, mid, k_stop) > ft ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
  };
  struct Y {
    double x, v, s;
  };
  auto force = [&](const Y& y, double* r_out) {
    if (st.k_tire > 0) {
      *r_out = rate(y.x, y.s);
      return st.k_tire * std::max(0.0, y.x - y.s);
    }
    *r_out = y.v;
    return y.x > 0 ? std::max(0.0, st.Load(y.x, y.v, k_stop)) : 0.0;
  };
  auto f = [&](const Y& y) {
    double r = 0;
    const double F = force(y, &r);
    return Y{y.v, kG - F / mass, st.k_tire > 0 ? r : 0.0};
  };
  Y y{0, v0, 0};
  Peaks p;
  for (double t = 0; t < t_end; t += h) {
    const Y k1 = f(y);
    const Y k2 = f({y.x + 0.5 * h * k1.x, y.v + 0.5 * h * k1.v, y.s + 0.5 * h * k1.s});
    const Y k3 = f({y.x + 0.5 * h * k2.x, y.v + 0.5 * h * k2.v, y.s + 0.5 * h * k2.s});
    const Y k4 = f({y.x + h * k3.x, y.v + h * k3.v, y.s + h * k3.s});
    y.x += h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
    y.v += h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
    y.s = std::max(0.0, y.s + h / 6 * (k1.s + 2 * k2.s + 2 * k3.s + k4.s));
    double r = 0;
    const double F = force(y, &r);
    const double stroke = st.k_tire > 0 ? y.s : std::max(0.0, y.x);
    p.max_stroke = std::max(p.max_stroke, stroke);
    if (F > p.peak_force) p.peak_force = F, p.t_peak = t + h;
  }
  return p;
}

Peaks RunEngine(const Model& model) {
  Simulation sim(model);
  Peaks p;
  const int64_t n = std::llround(model.t_end / model.dt);
  for (int64_t k = 0; k < n; ++k) {
    REQUIRE(sim.Step());
    const SpringState& sp = sim.state().h.springs[0];
    p.max_stroke = std::max(p.max_stroke, sp.gear.stroke);
    if (sp.force > p.peak_force) p.peak_force = sp.force, p.t_peak = sim.state().t;
  }
  return p;
}

TEST_CASE("the gas spring load at fixed strokes is A_p (p0 (V0 / (V0 - A_p s))^n - p_atm)",
          "[gear]") {
  const Strut st;
  const Model model = Compile(DropSpec(st, 1e-5, 3.0, 0.01));
  REQUIRE(model.gear.size() == 1);
  const OleoStrut& g = model.gear[0];
  for (double s : {0.0, 0.05, 0.1, 0.2, 0.29, 0.3}) {
    INFO("stroke " << s);
    const double expect = st.A * (st.p0 * std::pow(st.V0 / (st.V0 - st.A * s), st.n) - st.p_atm);
    CHECK(OleoGasForce(g, s) == Approx(expect).epsilon(1e-13));
  }
  // Fully extended it holds the preload (p0 - p_atm) A_p; beyond the stroke
  // the gas is held and the stop takes over.
  CHECK(OleoGasForce(g, 0.0) == Approx((st.p0 - st.p_atm) * st.A).epsilon(1e-14));
  CHECK(OleoGasForce(g, 0.4) == OleoGasForce(g, 0.3));
  // The static stroke under a load inverts the formula.
  const double W = 30000;
  const double s_w = OleoStaticStroke(g, W);
  CHECK(OleoGasForce(g, s_w) == Approx(W).epsilon(1e-12));
}

TEST_CASE("the default outside pressure is one atmosphere in the model's units", "[gear]") {
  Strut st;
  ModelSpec spec = DropSpec(st, 1e-5, 3.0, 0.01);
  spec.springs[0].oleo->p_atm.reset();
  CHECK(Compile(spec).gear[0].p_atm == Approx(101325.0).epsilon(1e-15));
  // in-lbf-s: psi. The strut in inches and pounds (p0 = 217.6 psi).
  spec.units = "in-lbf-s";
  spec.gravity.reset();
  OleoSpec& o = *spec.springs[0].oleo;
  o.piston_area = 15.5, o.p0 = 217.6, o.v0 = 244.1, o.stroke = 11.8, o.hydraulic_area = 15.5;
  o.oil_density.reset();
  o.seal_velocity.reset();
  o.orifice_area = 1.085;
  spec.masses[0].mass = 5.71;
  spec.masses[0].position.xyz = {0, 0, -40};
  spec.springs[0].length = 31.5;
  const Model m = Compile(spec);
  CHECK(m.gear[0].p_atm == Approx(14.6959).epsilon(1e-5));
  // 850 kg/m³ in lbf s² / in⁴, 1 mm/s in in/s.
  CHECK(m.gear[0].oil_density == Approx(850.0 * std::pow(0.0254, 3) / (0.45359237 * 9.80665 / 0.0254))
                                     .epsilon(1e-12));
  CHECK(m.gear[0].seal_velocity == Approx(1e-3 / 0.0254).epsilon(1e-12));
}

TEST_CASE("a mass dropped on one strut follows an independent integration (max stroke, peak load 1 %)",
          "[gear]") {
  const Strut st;
  const double dt = GENERATE(1e-5, 2e-5);
  INFO("dt " << dt);
  const Model model = Compile(DropSpec(st, dt, 3.0, 0.25));
  const Peaks ref = Reference(st, 3.0, 0.25, model.gear[0].stop_stiffness);
  const Peaks got = RunEngine(model);
  INFO("reference max stroke " << ref.max_stroke << " peak " << ref.peak_force << " at " << ref.t_peak);
  INFO("engine    max stroke " << got.max_stroke << " peak " << got.peak_force << " at " << got.t_peak);
  // The peak is not the touchdown load: it comes late in the stroke.
  REQUIRE(ref.t_peak > 0.05);
  REQUIRE(ref.max_stroke < st.S);
  CHECK(got.max_stroke == Approx(ref.max_stroke).epsilon(0.01));
  CHECK(got.peak_force == Approx(ref.peak_force).epsilon(0.01));
  // Tighter than the issue asks: the engine's first-order contact start.
  CHECK(got.max_stroke == Approx(ref.max_stroke).epsilon(1e-3));
  CHECK(got.peak_force == Approx(ref.peak_force).epsilon(1e-3));
}

TEST_CASE("a strut with a tire in series follows an independent integration, both carrying one load",
          "[gear]") {
  Strut st;
  st.k_tire = 4e5;
  const double dt = GENERATE(1e-5, 2e-5);
  INFO("dt " << dt);
  const Model model = Compile(DropSpec(st, dt, 3.0, 0.25));
  const Peaks ref = Reference(st, 3.0, 0.25, model.gear[0].stop_stiffness);
  INFO("reference max stroke " << ref.max_stroke << " peak " << ref.peak_force << " at " << ref.t_peak);
  Simulation sim(model);
  Peaks got;
  double worst_mismatch = 0;
  const int64_t n = std::llround(model.t_end / model.dt);
  for (int64_t k = 0; k < n; ++k) {
    REQUIRE(sim.Step());
    const SpringState& sp = sim.state().h.springs[0];
    const GearState& g = sp.gear;
    got.max_stroke = std::max(got.max_stroke, g.stroke);
    got.peak_force = std::max(got.peak_force, sp.force);
    // Stroking, the tire and the strut carry the same load.
    if (g.stroke > 0) {
      const double strut = g.gas_force + g.stop_force + g.orifice_force + g.seal_force;
      worst_mismatch = std::max(worst_mismatch, std::abs(g.tire_force - strut) / std::max(1.0, g.tire_force));
    }
  }
  INFO("engine    max stroke " << got.max_stroke << " peak " << got.peak_force);
  REQUIRE(ref.max_stroke > 0.05);
  CHECK(got.max_stroke == Approx(ref.max_stroke).epsilon(0.01));
  CHECK(got.peak_force == Approx(ref.peak_force).epsilon(0.01));
  // Solved to round-off of the stroke times the steepest slope (seal / Δt).
  CHECK(worst_mismatch < 1e-8);
}

TEST_CASE("a metering pin sets the orifice area by stroke", "[gear]") {
  Strut st;
  st.pin = {{0.0, 1.2e-3}, {0.1, 1e-3}, {0.2, 6e-4}, {0.3, 4e-4}};
  const Model model = Compile(DropSpec(st, 1e-5, 3.0, 0.25));
  const OleoStrut& g = model.gear[0];
  for (double s : {0.0, 0.05, 0.1, 0.15, 0.25, 0.3, 0.35}) {
    INFO("stroke " << s);
    const double ca = st.cd * st.Area(s);
    CHECK(OleoOrificeCoefficient(g, model.curves, s) ==
          Approx(0.5 * st.rho * std::pow(st.Ah, 3) / (ca * ca)).epsilon(1e-13));
  }
  // The drop with the pin against the reference.
  const Peaks ref = Reference(st, 3.0, 0.25, g.stop_stiffness);
  const Peaks got = RunEngine(model);
  INFO("reference max stroke " << ref.max_stroke << " peak " << ref.peak_force);
  INFO("engine    max stroke " << got.max_stroke << " peak " << got.peak_force);
  CHECK(got.max_stroke == Approx(ref.max_stroke).epsilon(0.01));
  CHECK(got.peak_force == Approx(ref.peak_force).epsilon(0.01));
  // A closing pin makes a different pulse than the constant orifice.
  const Peaks plain = Reference(Strut{}, 3.0, 0.25, g.stop_stiffness);
  CHECK(std::abs(plain.max_stroke - ref.max_stroke) > 0.01);
}

TEST_CASE("a strut that bottoms books gas, stop, tire, orifice and seal energy and the balance closes",
          "[gear][energy]") {
  Strut st;
  st.k_tire = 6e5;
  st.k_stop = 2e7;
  st.Ao = 1.2e-3;  // a large orifice: too little damping, so it bottoms
  const double v0 = 6.0;
  const Model model = Compile(DropSpec(st, 1e-5, v0, 0.4));
  Simulation sim(model);
  const double ke0 = 0.5 * 1000 * v0 * v0;
  double de_prev = 0, max_stop = 0, min_force = 0, worst_drift = 0;
  double s_max = 0, gas_at_max = 0, tire_at_max = 0, d_at_max = 0;
  bool de_falls = false;
  const int64_t n = std::llround(model.t_end / model.dt);
  for (int64_t k = 0; k < n; ++k) {
    REQUIRE(sim.Step());
    const SpringState& sp = sim.state().h.springs[0];
    if (sp.damping_work < de_prev) de_falls = true;
    de_prev = sp.damping_work;
    max_stop = std::max(max_stop, sp.gear.stop_force);
    min_force = std::min(min_force, sp.force);
    if (sp.gear.stroke > s_max) {
      s_max = sp.gear.stroke;
      gas_at_max = sp.gear.gas_work;
      tire_at_max = sp.gear.tire_work;
      d_at_max = sp.gear.tire_deflection;
    }
    if (k % 100 == 0) {
      const EnergyTotals e = ComputeEnergy(model, sim.state());
      worst_drift = std::max(worst_drift, std::abs(e.total - sim.monitors().energy0.total));
    }
  }
  const SpringState& sp = sim.state().h.springs[0];
  const GearState& g = sp.gear;
  INFO("max stroke " << s_max);
  CHECK(max_stop > 0);        // it hit the stop
  CHECK(g.stop_work >= 0);
  CHECK(g.orifice_work > 0);
  CHECK(g.seal_work > 0);
  CHECK_FALSE(de_falls);      // dissipation never decreases
  CHECK(min_force >= 0);      // the ground never pulls
  CHECK(sp.crush_work == Approx(g.gas_work + g.stop_work + g.tire_work).margin(1e-9));
  CHECK(sp.damping_work == Approx(g.orifice_work + g.seal_work).epsilon(1e-12));
  // The booked gas work at full stroke is the gas spring's potential energy,
  // the closed form p0 V0 / (n - 1) ((V0 / V)^(n-1) - 1) - p_atm A s (the gas
  // is held beyond the stroke); the tire's is ½ k d².
  const double s = std::min(s_max, st.S);
  const double V = st.V0 - st.A * s;
  const double U = st.p0 * st.V0 / (st.n - 1) * (std::pow(st.V0 / V, st.n - 1) - 1) -
                   st.p_atm * st.A * s + OleoGasForce(model.gear[0], st.S) * (s_max - s);
  CHECK(gas_at_max == Approx(U).epsilon(1e-5));
  CHECK(tire_at_max == Approx(0.5 * st.k_tire * d_at_max * d_at_max).epsilon(1e-5));
  // E_TOT = KE + PE + SE + DE + CE + FE - EW holds to the integrator's error.
  INFO("largest |E_TOT - E_TOT(0)| " << worst_drift << " J of KE " << ke0);
  CHECK(worst_drift < 1e-4 * ke0);
}

TEST_CASE("after lift-off the strut extends back to its stop and the ground never pulls", "[gear]") {
  Strut st;
  st.Ao = 2.5e-3;  // little damping: the mass bounces off
  st.Fs = 0;
  const Model model = Compile(DropSpec(st, 1e-5, 3.0, 0.6, 400));
  Simulation sim(model);
  bool left = false;
  double min_force = 0;
  const int64_t n = std::llround(model.t_end / model.dt);
  for (int64_t k = 0; k < n && !left; ++k) {
    REQUIRE(sim.Step());
    const SpringState& sp = sim.state().h.springs[0];
    min_force = std::min(min_force, sp.force);
    left = sim.state().t > 0.05 && !sp.in_contact && sim.state().y.v_W[0].z() < 0;
  }
  REQUIRE(left);
  // Airborne: the strut extends under its gas against the orifice, to 0.
  for (int k = 0; k < 5000; ++k) REQUIRE(sim.Step());
  const SpringState& sp = sim.state().h.springs[0];
  CHECK(sp.force == 0);
  CHECK(sp.gear.stroke == 0);
  CHECK(min_force >= 0);
}

// A recording sink: the channels described and every row.
struct RowSink : OutputSink {
  std::vector<ChannelInfo> channels;
  std::vector<std::vector<double>> rows;
  RunSummary summary;
  void Begin(const Model&, const std::vector<ChannelInfo>& c) override { channels = c; }
  void Write(const double* row) override { rows.emplace_back(row, row + ChannelRowWidth(channels)); }
  void End(const Model&, const RunSummary& s) override { summary = s; }
  const ChannelInfo* Find(const std::string& path) const {
    for (const ChannelInfo& c : channels)
      if (c.path == path) return &c;
    return nullptr;
  }
};

TEST_CASE("the strut channels and metrics run over the springs of a model with a strut, NaN for "
          "its crush springs, and are absent from a model without one",
          "[gear]") {
  Strut st;
  ModelSpec s = DropSpec(st, 1e-5, 3.0, 0.05);
  SpringSpec pad;
  pad.id = "pad";
  pad.at = "body";
  pad.length = 0.5;  // touches down after the strut
  pad.stiffness = 1e5;
  pad.path = "/springs/1";
  s.springs.push_back(pad);
  const Model model = Compile(s);
  RowSink sink;
  RunSimulation(model, &sink);
  const ChannelInfo* stroke = sink.Find("springs/stroke");
  REQUIRE(stroke != nullptr);
  CHECK(stroke->count == 2);
  CHECK(stroke->units == "m");
  double s_max = 0;
  for (const std::vector<double>& row : sink.rows) {
    s_max = std::max(s_max, row[stroke->offset]);
    CHECK(std::isnan(row[stroke->offset + 1]));  // the crush spring
  }
  CHECK(s_max > 0.01);
  CHECK(sink.summary.Metric("springs/gear/max_stroke", -1) == s_max);
  CHECK(std::isnan(sink.summary.Metric("springs/pad/max_stroke", -1)));
  CHECK(sink.summary.Metric("springs/gear/orifice_energy", -1) > 0);
  for (const char* ch : {"springs/stroke_rate", "springs/tire_deflection", "springs/gas_force",
                         "springs/orifice_force", "springs/seal_force", "springs/stop_force"})
    CHECK(sink.Find(ch) != nullptr);

  // Without a strut: neither the channels nor the metrics.
  s.springs.erase(s.springs.begin());
  s.springs[0].path = "/springs/0";
  RowSink crush_only;
  RunSimulation(Compile(s), &crush_only);
  CHECK(crush_only.Find("springs/force") != nullptr);
  CHECK(crush_only.Find("springs/stroke") == nullptr);
  CHECK(crush_only.summary.Metric("springs/pad/max_stroke", -1) == -1);
  CHECK(crush_only.summary.Metric("springs/pad/max_crush", -1) > 0);
}

TEST_CASE("bad oleo struts are refused with the path of the value", "[gear][input]") {
  const Strut st;
  auto message = [](const ModelSpec& spec) {
    try {
      Compile(spec);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  ModelSpec s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.springs[0].oleo->p0 = 9e4;
  CHECK_THAT(message(s), Catch::Contains("gear_test.json:/springs/0/p0: p0 is the absolute gas pressure"));
  s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.springs[0].oleo->v0 = 0.002;
  CHECK_THAT(message(s), Catch::Contains("/springs/0/v0: the gas volume must stay > 0 at full stroke"));
  s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.springs[0].oleo->has_orifice = false;
  CHECK_THAT(message(s), Catch::Contains("/springs/0/orifice: missing orifice"));
  s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.springs[0].oleo->orifice_area.reset();
  s.springs[0].oleo->metering_pin = TablePoints{{0, 5e-4}, {0.2, 4e-4}, {0.1, 3e-4}};
  CHECK_THAT(message(s), Catch::Contains("/springs/0/orifice/metering_pin/2/0: stroke must increase"));
  s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.springs[0].oleo->metering_pin = TablePoints{{0, 5e-4}};
  CHECK_THAT(message(s), Catch::Contains("/springs/0/orifice: give either area or metering_pin"));
  s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.springs[0].oleo->cd = 1.5;
  CHECK_THAT(message(s), Catch::Contains("/springs/0/orifice/cd: must be in (0, 1]"));
  s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.springs[0].oleo->piston_area.reset();
  CHECK_THAT(message(s), Catch::Contains("/springs/0/piston_area: missing piston_area"));
  s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.springs[0].oleo->has_tire = true;
  s.springs[0].oleo->tire_path = "/springs/0/tire";
  s.springs[0].oleo->tire_curve = "nowhere";
  CHECK_THAT(message(s), Catch::Contains("/springs/0/tire: unknown curve \"nowhere\""));
  s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.springs[0].damping = 100;
  CHECK_THAT(message(s), Catch::Contains("/springs/0: an oleo strut takes no crush"));
  s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.ground.stiffness = 1e7;
  CHECK_THAT(message(s), Catch::Contains("/springs/0/type: an oleo strut on soft ground"));
  s = DropSpec(st, 1e-5, 3.0, 0.01);
  s.springs[0].type = "tyre";
  CHECK_THAT(message(s), Catch::Contains("/springs/0/type: unknown spring type \"tyre\""));
}

}  // namespace
}  // namespace openkrash

namespace openkrash {
namespace {

// The strut drop with a tire and a lifting surface, every number written in
// the unit system `units` (defaults left to Compile: p_atm, oil density,
// seal velocity, air density, gravity).
ModelSpec LandingIn(const std::string& units) {
  double L = 1, F = 1;  // one length / force unit in m / N
  if (units == "in-lbf-s") L = 0.0254, F = 0.45359237 * 9.80665;
  if (units == "mm-t-s") L = 1e-3, F = 1.0;
  const double M = F / L;  // mass unit (force s² / length) in kg
  ModelSpec s;
  s.file = "units.json";
  s.units = units;
  s.run.dt = 1e-5, s.run.output_dt = 1e-4, s.run.t_end = 0.15;
  s.initial.velocity = {20 / L, 0, 2.5 / L};
  s.initial.height = 0.0;
  MassSpec m;
  m.id = "body";
  m.mass = 1000 / M;
  m.inertia = {300 / (M * L * L), 500 / (M * L * L), 600 / (M * L * L)};
  m.path = "/masses/0";
  m.position.xyz = {0, 0, -1.0 / L};
  m.position.path = "/masses/0/position";
  s.masses.push_back(m);
  SpringSpec g;
  g.id = "gear";
  g.at = "body";
  g.length = 0.8 / L;
  g.type = "oleo";
  g.friction = 0.1;
  g.path = "/springs/0";
  OleoSpec o;
  o.piston_area = 0.01 / (L * L), o.p0 = 1.5e6 * L * L / F, o.v0 = 0.004 / (L * L * L), o.stroke = 0.3 / L;
  o.seal_friction = 500 / F;
  o.has_orifice = true, o.cd = 0.7, o.orifice_path = "/springs/0/orifice";
  o.metering_pin = TablePoints{{0, 9e-4 / (L * L)}, {0.3 / L, 4e-4 / (L * L)}};
  o.has_tire = true, o.tire_stiffness = 4e5 * L / F, o.tire_path = "/springs/0/tire";
  g.oleo = o;
  s.springs.push_back(g);
  AeroSpec a;
  a.at = {{"body", 1.0}};
  a.reference_area = 8 / (L * L), a.reference_chord = 1.2 / L;
  a.CL0 = 0.3, a.CL_alpha = 4.5, a.CD0 = 0.03, a.Cm_alpha = -0.5, a.Cm_q = -6;
  a.path = "/aero";
  s.aero.push_back(a);
  return s;
}

TEST_CASE("a strut landing with lift gives the same physical answer in SI, in-lbf-s and mm-t-s", "[gear][aero][units]") {
  struct Result {
    double stroke, force, z, pitch;
  };
  auto run = [](const std::string& units) {
    double L = 1, F = 1;
    if (units == "in-lbf-s") L = 0.0254, F = 0.45359237 * 9.80665;
    if (units == "mm-t-s") L = 1e-3, F = 1.0;
    const Model m = Compile(LandingIn(units));
    Simulation sim(m);
    Result r{0, 0, 0, 0};
    const int64_t n = std::llround(m.t_end / m.dt);
    for (int64_t k = 0; k < n; ++k) {
      REQUIRE(sim.Step());
      const SpringState& sp = sim.state().h.springs[0];
      r.stroke = std::max(r.stroke, sp.gear.stroke * L);
      r.force = std::max(r.force, sp.force * F);
    }
    r.z = sim.state().y.p_W[0].z() * L;
    r.pitch = Euler321FromQuat(sim.state().y.q_WB[0]).y();
    return r;
  };
  const Result si = run("SI");
  REQUIRE(si.stroke > 0.02);
  for (const char* units : {"in-lbf-s", "mm-t-s"}) {
    INFO(units);
    const Result u = run(units);
    // Round-off only: the unit conversions of the inputs (1e-16) grown by
    // the run (contact and the strut's Newton solve).
    CHECK(u.stroke == Approx(si.stroke).epsilon(1e-9));
    CHECK(u.force == Approx(si.force).epsilon(1e-9));
    CHECK(u.z == Approx(si.z).epsilon(1e-9));
    CHECK(u.pitch == Approx(si.pitch).epsilon(1e-8).margin(1e-12));
  }
}

}  // namespace
}  // namespace openkrash
