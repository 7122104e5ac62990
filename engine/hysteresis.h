#pragma once
// KR loading / unloading / reloading of one beam direction (seed Figure 6,
// after the KRASH 85 user's guide, DOT/FAA/CT-85/11, "Load-deflection
// unloading/reloading"; the manual text was not at hand, the rules below are
// the project's reading of the figure).
//
// The direction follows a backbone Curve C while loading and an elastic line
// of slope k (the beam's elastic stiffness in that direction) otherwise. The
// upper branch is C(u) for u >= 0 and the lower branch C(u) for u <= 0; each
// branch is used shifted along d, F = C(d - s_side), and each remembers how
// far along it the direction has been (u_pos_max >= 0, u_neg_min <= 0).
//
//   1. Loading (moving away from 0 on a branch): F = C(d - s). Start: on the
//      virgin curve, s = 0.
//   2. Reversal on a branch at B = (dB, FB): unload on the elastic line
//      F = FB + k (d - dB). Its far end E is where the other branch resumes:
//      from that branch's furthest point u_far (0 if virgin), the first point
//      u* at which |C(u*)| >= |FB|; if the branch never reaches |FB|, its
//      peak. Then E = (dE, C(u*)) with dE = dB + (C(u*) - FB)/k, and the
//      branch shift becomes s = dE - u* (the plastic set carried over).
//      On a first excursion of a symmetric curve this is exactly "E at
//      F = -FB, then the negative curve resumes from its point of load -FB".
//      If the other branch had already been pushed beyond |FB| (hardening),
//      E sits at its previous load instead, so a branch never forgets damage.
//   3. Between E and B the direction moves on the elastic line both ways
//      (KR = 1); passing B it resumes the curve B-C-D with the old shift,
//      passing E the other branch with the new shift.
//   4. Reversal on the elastic line changes nothing; rules repeat for every
//      cycle, symmetrically.
// The update is path-exact: the state after a monotone move depends only on
// its end points, not on how many steps it took. With KR <= 1 on the whole
// curve (ValidateCurveStiffness) and loads of the sign of d, the work done
// W = ∫F dd never falls below the recoverable energy F²/2k.
//
// Curves marked nonlinear_elastic (gap, tension_only, compression_only)
// load and unload along the curve itself: F = C(d).
//
// KR reported: the tangent, slope/k of the branch in the direction of
// motion (1 on the elastic line). It can be negative on a softening branch.
// "Gone nonlinear" (HystIsNonlinear, latched): the direction has been on the
// curve at a point where the slope of the segment it arrived on, or the
// secant F/u, was below (1 - 1e-9) k. A curve whose initial slope is below k
// is therefore nonlinear from the first move.
//
// State is plain data: copy it to save, copy it back to restart bit-identically.
#include <type_traits>

#include "engine/curve.h"

namespace openkrash {

enum HystMode : int {
  kHystUpper = 0,             // on C(d - s_pos), u >= 0
  kHystElastic = 1,           // on the elastic line between d_lo and d_hi
  kHystLower = 2,             // on C(d - s_neg), u <= 0
  kHystNonlinearElastic = 3,  // curve.nonlinear_elastic(): F = C(d)
};

struct HystState {
  double d;          // current deflection
  double f;          // current load
  double s_pos;      // shift of the upper branch: u = d - s_pos
  double s_neg;      // shift of the lower branch
  double u_pos_max;  // furthest curve coordinate reached on the upper branch
  double u_neg_min;  // furthest (most negative) on the lower branch
  double d_anchor;   // a point of the elastic line (the last reversal B)
  double f_anchor;
  double d_lo;       // elastic line ends: joins the lower branch at d_lo,
  double d_hi;       //   the upper branch at d_hi
  double kr;         // tangent KR at the current point (see top)
  int mode;          // HystMode
  int yielded;       // 1 once the direction has gone nonlinear
};
static_assert(std::is_trivially_copyable_v<HystState> &&
              std::is_standard_layout_v<HystState>);

// Starts the direction on the virgin backbone at (d0, f0); the caller passes a
// point of the curve, f0 = curve.Load(d0) (typically 0, 0).
void HystInit(HystState& s, double d0 = 0.0, double f0 = 0.0);

// Moves the direction to d_new along the path from s.d (monotone within the
// call) and returns the new load; *kr_out (may be null) gets the tangent KR.
// k_elastic > 0. No allocation.
// segment_hint (may be null): the caller's cache of where on the curve the
// direction was (Curve::LoadAndSlope); it makes the lookup cheaper and
// never changes the result.
double HystUpdate(const Curve& curve, double k_elastic, HystState& s,
                  double d_new, double* kr_out, int* segment_hint = nullptr);

// True once the direction has left its initial elastic range (see top); used
// for the coupled-pair rule (z, θy), (y, θz).
inline bool HystIsNonlinear(const HystState& s) { return s.yielded != 0; }

// Deflection at zero load on the elastic line through the current point
// (0 for nonlinear-elastic curves).
double HystPermanentSet(const HystState& s, double k_elastic);

}  // namespace openkrash
