// Oleo-pneumatic shock strut with a tire in series (gear.h has the model).
#include "engine/gear.h"

#include <algorithm>
#include <cmath>

#include "engine/state.h"

namespace openkrash {
namespace {

// The strut's own load at stroke s and stroke rate r, and its parts.
struct StrutLoad {
  double gas, stop, orifice, seal;
  double total() const { return gas + stop + orifice + seal; }
};

StrutLoad StrutAt(const OleoStrut& g, const std::vector<Curve>& curves, double s, double r) {
  StrutLoad L;
  L.gas = OleoGasForce(g, s);
  L.stop = s > g.stroke ? g.stop_stiffness * (s - g.stroke) : 0.0;
  L.orifice = OleoOrificeCoefficient(g, curves, s) * r * std::abs(r);
  L.seal = OleoSealForce(g, r);
  return L;
}

// d F_gas / ds (0 beyond the full stroke, where the gas is held).
double GasSlope(const OleoStrut& g, double s) {
  if (s < 0 || s > g.stroke) return 0.0;
  const double V = g.v0 - g.piston_area * s;
  const double p = g.p0 * std::pow(g.v0 / V, g.n);
  return g.n * g.piston_area * g.piston_area * p / V;
}

// d F_strut / dr at rate r (orifice and seal).
double RateSlope(const OleoStrut& g, const std::vector<Curve>& curves, double s, double r) {
  const double vs = g.seal_velocity;
  double k = 2.0 * OleoOrificeCoefficient(g, curves, s) * std::abs(r);
  if (g.seal_friction > 0) {
    const double q = r * r + vs * vs;
    k += g.seal_friction * vs * vs / (q * std::sqrt(q));
  }
  return k;
}

double TireSlope(const OleoStrut& g, const std::vector<Curve>& curves, double d) {
  if (g.tire < 0 || d <= 0) return 0.0;
  return curves[g.tire].Slope(d, +1);
}

// Root in [lo, hi] of a residual that falls monotonically, R(lo) > 0 >=
// R(hi), from `guess`: Newton steps while they stay inside the bracket,
// halving otherwise; done when the Newton step is at round-off of s.
// `eval` returns R and sets *slope to dR/ds (<= 0, approximate).
template <class F>
double FallingRoot(double lo, double hi, double guess, F&& eval) {
  double s = guess > lo && guess < hi ? guess : 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    double slope = 0;
    const double r = eval(s, &slope);
    if (r == 0) break;
    if (r > 0) lo = s;
    else hi = s;
    const double step = slope < 0 ? -r / slope : 0.0;
    if (slope < 0 && std::abs(step) <= 4e-16 * std::max(std::abs(s), 1e-9)) break;
    if (hi - lo <= 4e-16 * std::max(1.0, std::abs(hi))) break;
    double next = s + step;
    if (!(slope < 0 && next > lo && next < hi)) next = 0.5 * (lo + hi);
    s = next;
  }
  return s;
}

}  // namespace

double OleoGasForce(const OleoStrut& g, double s) {
  const double sc = std::clamp(s, 0.0, g.stroke);
  const double ratio = g.v0 / (g.v0 - g.piston_area * sc);
  return g.piston_area * (g.p0 * std::pow(ratio, g.n) - g.p_atm);
}

double OleoOrificeCoefficient(const OleoStrut& g, const std::vector<Curve>& curves, double s) {
  const double area = g.metering >= 0 ? curves[g.metering].Load(std::max(s, 0.0)) : g.orifice_area;
  const double ca = g.cd * area;
  const double ah = g.hydraulic_area;
  return 0.5 * g.oil_density * ah * ah * ah / (ca * ca);
}

double OleoSealForce(const OleoStrut& g, double rate) {
  if (g.seal_friction <= 0) return 0.0;
  return g.seal_friction * rate / std::sqrt(rate * rate + g.seal_velocity * g.seal_velocity);
}

double OleoTireForce(const OleoStrut& g, const std::vector<Curve>& curves, double d) {
  if (g.tire < 0 || d <= 0) return 0.0;
  return std::max(0.0, curves[g.tire].Load(d));
}

double UpdateOleoStrut(const OleoStrut& g, const std::vector<Curve>& curves, double delta,
                       double rate, double dt, const SpringState& base, SpringState& next) {
  const GearState& g0 = base.gear;
  GearState& g1 = next.gear;
  const double s0 = g0.stroke;
  const bool stat = !(dt > 0);
  double s1 = 0, r1 = 0, dt1 = 0, force = 0;
  StrutLoad L{};
  if (g.tire >= 0) {
    // Massless wheel between strut and tire: s1 balances the two loads.
    auto residual = [&](double s, double* slope) {
      const double r = stat ? 0.0 : (s - s0) / dt;
      const StrutLoad Ls = StrutAt(g, curves, s, r);
      const double stop_k = s > g.stroke ? g.stop_stiffness : 0.0;
      *slope = -TireSlope(g, curves, delta - s) - GasSlope(g, s) - stop_k -
               (stat ? 0.0 : RateSlope(g, curves, s, r) / dt);
      return OleoTireForce(g, curves, delta - s) - Ls.total();
    };
    double slope0 = 0;
    const double hi = std::max({s0, delta, 0.0});
    // From the stroke the last rate reaches: Newton then takes 2-3 steps.
    if (residual(0.0, &slope0) > 0) s1 = FallingRoot(0.0, hi, s0 + g0.stroke_rate * dt, residual);
    r1 = stat ? 0.0 : (s1 - s0) / dt;
    dt1 = std::max(0.0, delta - s1);
    L = StrutAt(g, curves, s1, r1);
    force = OleoTireForce(g, curves, dt1);
  } else {
    // Rigid wheel: where would the strut be if the ground let go?
    double s_free = 0;
    if (!stat && s0 > 0) {
      auto residual = [&](double s, double* slope) {
        const double r = (s - s0) / dt;
        const double stop_k = s > g.stroke ? g.stop_stiffness : 0.0;
        *slope = -GasSlope(g, s) - stop_k - RateSlope(g, curves, s, r) / dt;
        return -StrutAt(g, curves, s, r).total();
      };
      double slope0 = 0;
      if (residual(0.0, &slope0) > 0) s_free = FallingRoot(0.0, s0, s0 + g0.stroke_rate * dt, residual);
    }
    if (delta > s_free) {
      // On the ground: the strut strokes with the penetration.
      s1 = delta;
      r1 = rate;
      L = StrutAt(g, curves, s1, r1);
      force = std::max(0.0, L.total());
    } else {
      s1 = s_free;
      r1 = stat ? 0.0 : (s1 - s0) / dt;
      L = StrutAt(g, curves, s1, r1);
    }
  }

  g1.stroke = s1;
  g1.stroke_rate = r1;
  g1.tire_deflection = dt1;
  g1.gas_force = L.gas;
  g1.stop_force = L.stop;
  g1.orifice_force = L.orifice;
  g1.seal_force = L.seal;
  g1.tire_force = g.tire >= 0 ? force : 0.0;
  g1.max_stroke = std::max(g0.max_stroke, s1);
  // Stored: ∫F dx of gas, stop and tire (trapezoid); dissipated: the
  // trapezoid of each power F ṡ >= 0 (DE never falls).
  g1.gas_work = g0.gas_work + 0.5 * (g0.gas_force + L.gas) * (s1 - s0);
  g1.stop_work = g0.stop_work + 0.5 * (g0.stop_force + L.stop) * (s1 - s0);
  g1.tire_work = g0.tire_work + 0.5 * (g0.tire_force + g1.tire_force) * (dt1 - g0.tire_deflection);
  g1.orifice_power = L.orifice * r1;
  g1.seal_power = L.seal * r1;
  g1.orifice_work = g0.orifice_work + 0.5 * (g0.orifice_power + g1.orifice_power) * dt;
  g1.seal_work = g0.seal_work + 0.5 * (g0.seal_power + g1.seal_power) * dt;

  next.crush.d = s1 + dt1;
  next.crush.f = force;
  next.crush.d_max = std::max(base.crush.d_max, s1 + dt1);
  next.crush.f_max = std::max(base.crush.f_max, force);
  next.crush.d_perm = 0;
  next.crush_work = base.crush_work + (g1.gas_work - g0.gas_work) + (g1.stop_work - g0.stop_work) +
                    (g1.tire_work - g0.tire_work);
  next.damping_work = base.damping_work + (g1.orifice_work - g0.orifice_work) +
                      (g1.seal_work - g0.seal_work);
  next.damping_power = g1.orifice_power + g1.seal_power;
  return force;
}

double OleoStiffnessBound(const OleoStrut& g, const std::vector<Curve>& curves) {
  const double k_strut = g.stop_stiffness + GasSlope(g, g.stroke);
  if (g.tire < 0) return k_strut;
  const double kt = curves[g.tire].MaxSlopePositive();
  return kt > 0 ? k_strut * kt / (k_strut + kt) : k_strut;
}

double OleoStaticStroke(const OleoStrut& g, double load) {
  if (load <= OleoGasForce(g, 0.0)) return 0.0;
  const double full = OleoGasForce(g, g.stroke);
  if (load > full) return g.stroke + (g.stop_stiffness > 0 ? (load - full) / g.stop_stiffness : 0.0);
  const double p_abs = load / g.piston_area + g.p_atm;
  return g.v0 / g.piston_area * (1.0 - std::pow(g.p0 / p_abs, 1.0 / g.n));
}

}  // namespace openkrash
