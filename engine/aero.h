#pragma once
// Aerodynamic loads from stability derivatives ("aero", docs/gear-and-aero.md; the seed's
// aerodynamic axes; docs/gear-and-aero.md).
//
// The angle of attack comes from the motion of the reference mass (the
// first one named): with its c.g. velocity in its body axes v_B = (u, v, w)
// (x forward, z down; still air, so the relative wind is -v),
//     α = atan2(w, u),   V² = u² + w²,   q̄ = ½ ρ V²,
// the wind projected on the body x-z plane as in KRASH (the aerodynamic
// axes are the body axes turned by α nose down about body y; the sideways
// wind component v carries no load). With q the body pitch rate,
//     L = q̄ S (CL0 + CL_α α)          along -z of the aerodynamic axes,
//     D = q̄ S (CD0 + CD_α2 α²)        along -x (against the motion),
//     M = q̄ S c (Cm0 + Cm_α α) + q̄ S c Cm_q q c / (2V)   about body y,
// (the last term written as ½ ρ V S c² Cm_q q / 2, which stays finite as
// V -> 0). Angles in radians, derivatives per radian. The force and the
// moment (a couple) are shared among the masses named by fraction and
// applied at their c.g.; their work is external work (EW).
#include <vector>

#include "engine/math.h"

namespace openkrash {

struct Model;
struct BodyStates;
struct Workspace;

// One aerodynamic surface (Model::aero).
struct AeroSurface {
  int ref_mass = -1;             // α and q from this mass (the first named)
  std::vector<int> mass;         // masses that carry the loads
  std::vector<double> fraction;  // their shares (sum 1)
  double rho = 0, area = 0, chord = 0;
  double CL0 = 0, CL_alpha = 0, CD0 = 0, CD_alpha2 = 0, Cm0 = 0, Cm_alpha = 0, Cm_q = 0;
};

// The whole load of surface a at the reference mass's motion: force and
// moment in ground axes, and α (rad).
struct AeroLoad {
  Vec3 force_W = Vec3::Zero();
  Vec3 moment_W = Vec3::Zero();
  double alpha = 0;
};
AeroLoad SurfaceLoad(const AeroSurface& a, const Mat3& R_WB, const Vec3& v_W, const Vec3& w_B);

// Adds every surface's shares to ws.force_W / ws.torque_W (ws.R_WB, ws.w_W
// set) and returns their power on the structure. No allocation.
double ComputeAeroForces(const Model& model, const BodyStates& y, Workspace& ws);

}  // namespace openkrash
