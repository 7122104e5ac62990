#include "engine/hysteresis.h"

#include <algorithm>
#include <cmath>

namespace openkrash {
namespace {

constexpr double kNonlinearTol = 1e-9;

// Reversal on a branch at the current point (s.d, s.f): build the elastic
// line and the far end E where the other branch resumes (rule 2).
void StartElastic(const Curve& curve, double k, HystState& s, int from_side) {
  s.d_anchor = s.d;
  s.f_anchor = s.f;
  s.mode = kHystElastic;
  if (from_side > 0) {
    s.d_hi = s.d;
    const auto r = curve.FirstReach(s.u_neg_min, std::max(s.f, 0.0), -1);
    const double f_e = std::min(r.f, s.f);
    s.d_lo = std::min(s.d + (f_e - s.f) / k, s.d_hi);
    s.s_neg = s.d_lo - r.u;
  } else {
    s.d_lo = s.d;
    const auto r = curve.FirstReach(s.u_pos_max, std::max(-s.f, 0.0), +1);
    const double f_e = std::max(r.f, s.f);
    s.d_hi = std::max(s.d + (f_e - s.f) / k, s.d_lo);
    s.s_pos = s.d_hi - r.u;
  }
}

// Latch "gone nonlinear" on arriving at curve coordinate u moving in `dir`.
void CheckYield(const Curve& curve, double k, HystState& s, double u, double f,
                int dir) {
  if (s.yielded) return;
  const double limit = (1.0 - kNonlinearTol) * k;
  const bool tangent_low = curve.Slope(u, -dir) < limit;
  const bool secant_low = std::fabs(f) < limit * std::fabs(u);
  if (tangent_low || secant_low) s.yielded = 1;
}

}  // namespace

void HystInit(HystState& s, double d0, double f0) {
  s = HystState{};
  s.d = d0;
  s.f = f0;
  s.u_pos_max = std::max(d0, 0.0);
  s.u_neg_min = std::min(d0, 0.0);
  s.d_anchor = d0;
  s.f_anchor = f0;
  s.d_lo = d0;
  s.d_hi = d0;
  s.kr = 1.0;
  s.mode = d0 < 0.0 ? kHystLower : kHystUpper;
}

double HystUpdate(const Curve& curve, double k, HystState& s, double d_new,
                  double* kr_out, int* hint) {
  const int dir = (d_new > s.d) - (d_new < s.d);
  if (curve.nonlinear_elastic() || s.mode == kHystNonlinearElastic) {
    s.mode = kHystNonlinearElastic;
    if (dir != 0) {
      double slope;
      s.f = curve.LoadAndSlope(d_new, dir, &slope, hint);
      s.kr = slope / k;
      CheckYield(curve, k, s, d_new, s.f, dir);
      s.d = d_new;
    }
    if (kr_out) *kr_out = s.kr;
    return s.f;
  }
  if (dir == 0) {
    if (kr_out) *kr_out = s.kr;
    return s.f;
  }
  // A monotone move crosses at most: a reversal, then one end of the line.
  for (int pass = 0; pass < 4; ++pass) {
    if (s.mode == kHystUpper) {
      if (dir < 0) {
        StartElastic(curve, k, s, +1);
        continue;
      }
      const double u = d_new - s.s_pos;
      double slope;
      s.f = curve.LoadAndSlope(u, +1, &slope, hint);
      s.kr = slope / k;
      s.u_pos_max = std::max(s.u_pos_max, u);
      CheckYield(curve, k, s, u, s.f, +1);
      break;
    }
    if (s.mode == kHystLower) {
      if (dir > 0) {
        StartElastic(curve, k, s, -1);
        continue;
      }
      const double u = d_new - s.s_neg;
      double slope;
      s.f = curve.LoadAndSlope(u, -1, &slope, hint);
      s.kr = slope / k;
      s.u_neg_min = std::min(s.u_neg_min, u);
      CheckYield(curve, k, s, u, s.f, -1);
      break;
    }
    // Elastic line: leave it past an end, else stay on it.
    if (dir > 0 && d_new > s.d_hi) {
      s.mode = kHystUpper;
      continue;
    }
    if (dir < 0 && d_new < s.d_lo) {
      s.mode = kHystLower;
      continue;
    }
    s.f = s.f_anchor + k * (d_new - s.d_anchor);
    s.kr = 1.0;
    break;
  }
  s.d = d_new;
  if (kr_out) *kr_out = s.kr;
  return s.f;
}

double HystPermanentSet(const HystState& s, double k) {
  if (s.mode == kHystNonlinearElastic) return 0.0;
  if (s.mode == kHystElastic) return s.d_anchor - s.f_anchor / k;
  return s.d - s.f / k;
}

}  // namespace openkrash
