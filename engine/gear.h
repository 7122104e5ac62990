#pragma once
// Landing gear: the oleo-pneumatic shock strut, a ground spring of
// "type": "oleo" (docs/gear-and-aero.md).
//
// The strut hangs from its mass or node along the spring's push direction;
// `length` reaches the bottom of the (unloaded) tire with the strut fully
// extended. The tip penetration δ along the strut axis (ground.cc) is taken
// up by the stroke s of the strut and the deflection d_t of the tire below
// it, δ = s + d_t, with both carrying the same load (the wheel is massless):
//
//   F_tire(d_t) = F_gas(s) + F_stop(s) + F_orifice(s, ṡ) + F_seal(ṡ)
//
//   F_gas     = A_p (p0 (V0 / (V0 - A_p s))^n - p_atm)
//               p0 is the absolute gas pressure fully extended (docs/gear-and-aero.md); the
//               atmosphere on the outside of the piston takes p_atm A_p off,
//               so the load that holds the airplane up is the gauge pressure
//               times A_p (set p_atm = 0 for the textbook formula A_p p0 (V0/(V0 - A_p s))^n as written).
//               Beyond the full stroke the gas stays at its full-stroke value.
//   F_stop    = k_stop (s - stroke) beyond the full stroke: the bottoming of
//               the strut, a stiff elastic element (energy stored, returned).
//   F_orifice = ½ ρ A_h³ ṡ|ṡ| / (C_d A_o(s))²: oil forced through the orifice;
//               A_o constant or a metering-pin table of stroke (linear in
//               between, held beyond the ends).
//   F_seal    = F_s ṡ / sqrt(ṡ² + v_s²): seal friction against the stroke rate,
//               regularised over v_s (default 1 mm/s) so that the load stays a
//               smooth function of the motion and the step an ODE step.
//   F_tire    = the tire's curve (elastic: it loads and unloads along the
//               curve) or k_t d_t; none: a rigid wheel, d_t = 0.
//
// The strut cannot extend past s = 0 (the extension stop carries whatever
// the gas preload holds in), and the ground never pulls: F >= 0.
//
// Solution. Without a tire the strut strokes with the penetration, s = δ,
// at the kinematic rate ṡ = δ̇ (ground.cc), while that gives a load >= 0;
// when the ground recedes faster than the strut can extend, the wheel
// leaves it and the strut extends freely, F_gas + F_orifice + F_seal = 0.
// With a tire the stroke is an internal state: per step, s(t+Δt) solves the
// load balance above with ṡ = (s(t+Δt) - s(t)) / Δt (backward Euler, so the
// massless wheel between the two springs stays stable at any Δt), by a
// bracketed Newton iteration on a residual that falls monotonically in s.
// At Δt = 0 (the first evaluation of a run, the initial balance) the strut
// is static: ṡ = 0.
//
// Energies (energy.h): the gas spring, the stop and the tire are stored
// energy booked in the spring's CE (crush work: ∫F dx of each element); the
// orifice and the seal friction dissipate into the spring's DE (∫F ṡ dt,
// each power >= 0, so DE never decreases). Work of the ground friction at
// the tire is the spring's FE, as for every spring.
#include <vector>

#include "engine/curve.h"

namespace openkrash {

struct SpringState;  // state.h

// One strut (Model::gear), in the model's units.
struct OleoStrut {
  int spring = -1;            // the ground spring it is
  double piston_area = 0;     // A_p, length²
  double p0 = 0;              // absolute gas pressure fully extended, force/length²
  double v0 = 0;              // gas volume fully extended, length³
  double n = 1;               // polytropic exponent
  double p_atm = 0;           // outside pressure, force/length²
  double stroke = 0;          // full stroke, length
  double stop_stiffness = 0;  // bottoming stiffness beyond the stroke, force/length
  double hydraulic_area = 0;  // A_h, length²
  double oil_density = 0;     // ρ, mass/length³
  double cd = 1;              // orifice discharge coefficient
  double orifice_area = 0;    // constant A_o, when metering < 0
  int metering = -1;          // curve of A_o(s) (Model::curves), or -1
  double seal_friction = 0;   // F_s, force
  double seal_velocity = 0;   // v_s, length/s
  int tire = -1;              // tire curve (Model::curves), -1: rigid wheel
};

// A strut's history (part of SpringState): the internal stroke and the
// energies of its elements.
struct GearState {
  double stroke = 0;          // s
  double stroke_rate = 0;     // ṡ
  double tire_deflection = 0; // d_t
  double gas_force = 0, stop_force = 0, orifice_force = 0, seal_force = 0, tire_force = 0;
  double gas_work = 0, stop_work = 0, tire_work = 0;  // stored (CE)
  double orifice_work = 0, seal_work = 0;             // dissipated (DE)
  double orifice_power = 0, seal_power = 0;           // at the last commit
  double max_stroke = 0;
};

// Gas load at stroke s (any s; held beyond the full stroke, 0 stroke below 0).
double OleoGasForce(const OleoStrut& g, double s);
// ½ ρ A_h³ / (C_d A_o(s))²: orifice load per ṡ|ṡ|.
double OleoOrificeCoefficient(const OleoStrut& g, const std::vector<Curve>& curves, double s);
// Seal friction at stroke rate ṡ.
double OleoSealForce(const OleoStrut& g, double rate);
// Tire load at deflection d (0 for d <= 0, and 0 for a rigid wheel).
double OleoTireForce(const OleoStrut& g, const std::vector<Curve>& curves, double d);

// Advances strut g from base (the spring's committed state) into next for
// tip penetration `delta` along the axis and the kinematic crush rate
// `rate`, over a step dt (0: static), and returns the axial ground load
// (>= 0). Books next.crush.d (δ taken up: s + d_t), next.crush.d_max, the
// spring's CE and DE, and the gear state. No allocation.
double UpdateOleoStrut(const OleoStrut& g, const std::vector<Curve>& curves, double delta,
                       double rate, double dt, const SpringState& base, SpringState& next);

// Stiffest the strut can present to its mass (stop plus gas at the full
// stroke, in series with the tire): for the stable time step.
double OleoStiffnessBound(const OleoStrut& g, const std::vector<Curve>& curves);

// The stroke at which the strut (and tire) carry `load` statically.
double OleoStaticStroke(const OleoStrut& g, double load);

}  // namespace openkrash
