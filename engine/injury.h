#pragma once
// Occupant injury criteria (docs/method.md, "Auxiliary results"): spinal
// DRI, the multi-axis Brinkley dynamic response (DRX/DRY/DRZ and beta), HIC, the Gadd severity index and
// the KRASH head-strike method. Every time history is sampled at a fixed dt;
// accelerations are in g (g0 = 9.80665 m/s^2) unless stated.
//
// Dynamic response models (DRI and Brinkley)
//   The occupant is a single-degree-of-freedom oscillator driven by the seat
//   (support) acceleration a(t):
//     delta'' + 2 zeta w delta' + w^2 delta = a(t),   DR = w^2 delta / g0.
//   Working in g units (a in g, delta in g s^2) gives DR = w^2 delta directly.
//   The spinal DRI uses w = 52.9 rad/s, zeta = 0.224 (Stech & Payne 1969,
//   AMRL-TR-66-157; MIL-S-9479); positive a = spinal compression (eyeballs
//   down), so callers pass the signed spine-axis component.
//
//   Integration is exact for an input linear between samples: with
//   z = (delta, delta', a, a') and a' constant over a step,
//     z(t + h) = exp(M h) z(t),  M = [0 1 0 0; -w^2 -2 zeta w 1 0; 0 0 0 1; 0 0 0 0],
//   so delta(t+h) = E00 delta + E01 delta' + E02 a_n + E03 (a_{n+1} - a_n)/h
//   (and likewise delta'). exp(M h) is computed once per (w, zeta, h) by
//   scaling and squaring with a Taylor series (4x4, converges to round-off).
//   Peaks are taken over the samples; between samples the response is
//   smooth, so the sampled peak is low by ~ (w h)^2 / 8 of the amplitude.
//
//   Closed forms used by the tests: a long step of A g gives
//     DRI = A (1 + exp(-zeta pi / sqrt(1 - zeta^2))) = 1.4857 A;
//   a short impulse dV (m/s) gives delta'(0+) = dV/g0 and a peak at
//   w_d t = acos(zeta), so
//     DRI = (w/g0) dV exp(-zeta acos(zeta) / sqrt(1 - zeta^2)) = 3.960 dV,
//   the "3.96 dV" rule of thumb.
//
// Brinkley dynamic response (multi-axis)
//   Source: Brinkley, Specker & Mosher, "Development of acceleration exposure
//   limits for advanced escape systems", AGARD-CP-472 (1990), as tabulated in
//   NASA/TM-2013-217380 (Lawrence et al., "Application of the Brinkley
//   Dynamic Response Criterion to Spacecraft Transient Dynamic Events") and
//   NASA-STD-3001 Vol. 2. Parameters per axis and sign of the response:
//     axis, sign            w (rad/s)  zeta   low    medium  high
//     x > 0 (eyeballs in)    62.8      0.20    35     40      46
//     x < 0 (eyeballs out)   60.8      0.04   -28    -35     -46
//     y > 0, y < 0           58.0      0.09   +-14   +-17    +-22
//     z > 0 (eyeballs down)  52.9      0.224   15.2   18.0    22.8
//     z < 0 (eyeballs up)    47.1      0.24   -13.4  -16.5   -20.4
//   The risk levels are ~0.5 %, ~5 % and ~50 % probability of injury
//   (Brinkley 1990). These values were transcribed from the literature
//   named above, not from a copy at hand: check them against the source
//   before certification use.
//   Each sign of an axis runs its own oscillator; DR_i(t) is the response of
//   the positive-sign model when that is > 0, else that of the negative-sign
//   model when that is < 0 (when both disagree the one nearer its limit
//   wins). beta(t) = sqrt(sum_i (DR_i(t) / DR_i,limit(sign))^2) and the
//   result is its maximum over time, for the chosen risk level.
//   Input sign convention: a_i is the support acceleration along occupant
//   axis i, in g, signed so that a positive value drives the positive DR
//   (x: toward eyeballs in, i.e. the seat back pushing the chest forward;
//   z: eyeballs down, i.e. the seat pan pushing up; y: either side, the
//   limits are symmetric).
//
// HIC and SI
//   HIC = max over t1 < t2, t2 - t1 <= W, of
//     (t2 - t1) [ (1/(t2 - t1)) int_t1^t2 a dt ]^2.5,
//   every pair of samples within the window (O(n w), not the longest-window
//   shortcut), with the cumulative trapezoidal integral. Windows with a
//   non-positive mean are skipped. a is the resultant head acceleration in g.
//   SI = int |a|^2.5 dt (trapezoidal).
//
// Head strike (KRASH's second method, SI units)
//   A head of mass m (kg) hits a surface at v (m/s). The surface force
//   follows the load-deflection curve F(d) (points (d, F), linear between
//   them, from (0, 0) to the first point, extrapolated beyond the last with
//   the last segment's slope) while loading; on unloading it falls along the
//   elastic line F = F(d_max) - k_u (d_max - d), floored at 0. m d'' = -F,
//   integrated by velocity Verlet at the given dt until the head leaves the
//   surface (d back to 0 or F = 0 while moving out); the end time is
//   interpolated within the last step. For a linear surface of stiffness k:
//   peak deceleration v sqrt(k/m), contact time pi sqrt(m/k).
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace openkrash {

inline constexpr double kStandardGravity = 9.80665;  // m/s^2, g0

// Spinal DRI model (Stech & Payne).
inline constexpr double kDriOmega = 52.9;  // rad/s
inline constexpr double kDriZeta = 0.224;

// Exact discretisation of delta'' + 2 zeta w delta' + w^2 delta = a(t) for a
// input linear between samples; usable online (Step per sample, no heap).
class ResponseOscillator {
 public:
  ResponseOscillator(double omega, double zeta, double dt);
  // At rest: delta = delta' = 0, previous input a0.
  void Reset(double a0 = 0.0);
  // Advances one dt with the input ramping from the previous value to a;
  // returns DR = w^2 delta (input in g -> DR dimensionless).
  double Step(double a);
  double response() const { return omega_ * omega_ * delta_; }
  double omega() const { return omega_; }
  double zeta() const { return zeta_; }
  // The oscillator's history (δ, δ', previous input), for restarts.
  struct History {
    double delta, rate, a_prev;
  };
  History history() const { return {delta_, rate_, a_prev_}; }
  void set_history(const History& h) {
    delta_ = h.delta;
    rate_ = h.rate;
    a_prev_ = h.a_prev;
  }

 private:
  double omega_, zeta_, dt_;
  double e_[2][4];  // rows delta, delta' of exp(M dt)
  double delta_ = 0.0, rate_ = 0.0, a_prev_ = 0.0;
};

struct DriResult {
  double dri_max = 0.0;  // peak compression, >= 0
  double t_max = 0.0;    // s, time of dri_max (0 when the peak is 0)
  double dri_min = 0.0;  // peak tension, <= 0
  double t_min = 0.0;
};

// DRI of the spine-axis acceleration a_g[0..n) (g, + = compression),
// starting at rest with a(t) linear between samples. Throws
// std::invalid_argument for dt <= 0.
DriResult ComputeDri(const double* a_g, size_t n, double dt);
// The same, writing DRI(t) at every sample into dri_out[0..n).
DriResult ComputeDriHistory(const double* a_g, size_t n, double dt,
                            double* dri_out);

// Probability-of-spinal-injury band for a DRI (compression) value, from the
// Brinkley z > 0 risk levels (AGARD-CP-472): 15.2 ~ 0.5 %, 18.0 ~ 5 %,
// 22.8 ~ 50 %. Returns "< 0.5 %", "0.5-5 %", "5-50 %" or "> 50 %"; the upper
// threshold of a band belongs to the next band. (STANAG 4569 / AEP-55 quotes
// 17.7 for 10 % risk on a different population; not mixed in here.)
const char* SpinalInjuryRiskBand(double dri);

enum class BrinkleyRisk { kLow = 0, kMedium = 1, kHigh = 2 };

struct BrinkleyAxisModel {
  double omega_pos, zeta_pos;  // model for DR > 0
  double omega_neg, zeta_neg;  // model for DR < 0
  double limit_pos[3];         // low, medium, high, > 0
  double limit_neg[3];         // low, medium, high, < 0
};
// x, y, z models of the table above.
const BrinkleyAxisModel& BrinkleyModel(int axis);

struct BrinkleyResult {
  double dr_max[3] = {0, 0, 0};  // per axis, peak of DR > 0 (>= 0)
  double t_max[3] = {0, 0, 0};
  double dr_min[3] = {0, 0, 0};  // per axis, peak of DR < 0 (<= 0)
  double t_min[3] = {0, 0, 0};
  double beta = 0.0;  // max over t of sqrt(sum (DR_i/limit_i)^2)
  double t_beta = 0.0;
  BrinkleyRisk risk = BrinkleyRisk::kLow;  // level beta refers to
};

// a_x, a_y, a_z: n samples each (g), any may be nullptr for a zero input.
BrinkleyResult ComputeBrinkley(const double* a_x, const double* a_y,
                               const double* a_z, size_t n, double dt,
                               BrinkleyRisk risk);

struct HicResult {
  double hic = 0.0;
  double t1 = 0.0;  // s, from the first sample
  double t2 = 0.0;
};

// Exact HIC over all windows up to max_window_s (> 0). Throws
// std::invalid_argument for dt <= 0 or max_window_s <= 0.
HicResult ComputeHic(const double* a_res_g, size_t n, double dt,
                     double max_window_s);
inline HicResult ComputeHic15(const double* a, size_t n, double dt) {
  return ComputeHic(a, n, dt, 0.015);
}
inline HicResult ComputeHic36(const double* a, size_t n, double dt) {
  return ComputeHic(a, n, dt, 0.036);
}

// Gadd severity index int |a|^2.5 dt (a in g, t in s).
double ComputeSeverityIndex(const double* a_g, size_t n, double dt);

struct HeadStrikeResult {
  std::vector<double> accel_g;  // deceleration magnitude F/(m g0), from t=0
  double dt = 0.0;              // s, sample spacing of accel_g
  HicResult hic15, hic36;
  double si = 0.0;
  double peak_g = 0.0;
  double max_deflection_m = 0.0;
  double contact_time_s = 0.0;
  double rebound_velocity_mps = 0.0;  // outward speed when the head leaves
};

// curve: (d [m], F [N]) points, d strictly increasing, d >= 0, F >= 0.
// k_unload (N/m) <= 0 selects the initial slope of the curve. Throws
// std::invalid_argument for bad input and std::runtime_error when the head
// does not leave the surface within max_time_s.
HeadStrikeResult SimulateHeadStrike(
    double mass_kg, double velocity_mps,
    const std::vector<std::pair<double, double>>& curve, double k_unload = 0.0,
    double dt = 1e-5, double max_time_s = 1.0);

}  // namespace openkrash
