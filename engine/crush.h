#pragma once
// External (ground) crush spring: compression only, elastic unloading,
// permanent crush (docs/ground-contact.md; docs/curves.md, "Crush springs").
//
// d is the crush (tip penetration, >= 0 when in contact). With the largest
// crush so far d_max and its load F_max = C(d_max):
//   loading   d >= d_max:          F = C(d), d_max and F_max follow;
//   unloading/reloading d < d_max: F = max(0, F_max + k_line (d - d_max)),
//                                   i.e. along one elastic line that reaches
//                                   the curve again at d_max;
//   permanent crush                 d_p = d_max - F_max / k_line;
//   slack for d < d_p (the spring never pulls).
// k_line is the unloading slope k_u raised, only where needed, to
//   max(k_u, F_max/d_max, F_max² / (2 ∫_0^d_max C)):
// the second bound keeps d_p >= 0, the third keeps the energy given back on
// unloading, F_max²/2k_line, below the energy the crush absorbed (no negative
// strain energy, even for a stiffening curve and a soft k_u). For the usual
// curves (concave, k_u >= initial slope) k_line = k_u.
// The result depends only on d_new and the state (path-exact); state is
// plain data for bit-identical restarts.
#include <type_traits>

#include "engine/curve.h"

namespace openkrash {

struct CrushState {
  double d;       // current crush
  double f;       // current load (>= 0)
  double d_max;   // largest crush reached
  double f_max;   // curve load at d_max
  double d_perm;  // permanent crush d_max - f_max/k_line
  double k_line;  // unloading/reloading slope in use (0 before any contact)
};
static_assert(std::is_trivially_copyable_v<CrushState> &&
              std::is_standard_layout_v<CrushState>);

void CrushInit(CrushState& s);

// Default unloading slope: the curve's initial slope, or, if that is 0 (a
// curve that starts with a gap), its largest slope at d >= 0.
double CrushDefaultUnloadSlope(const Curve& curve);

// Moves the spring to crush d_new (any sign; d_new <= 0 is out of contact)
// and returns the load (>= 0). k_unload > 0. No allocation.
double CrushUpdate(const Curve& curve, double k_unload, CrushState& s,
                   double d_new);

inline double CrushPermanent(const CrushState& s) { return s.d_perm; }

}  // namespace openkrash
