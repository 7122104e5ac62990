#include "engine/dynamics.h"

#include "engine/aero.h"
#include "engine/beam.h"
#include "engine/ground.h"
#include "engine/lane_vec.h"
#include "engine/mass_lanes.h"
#include "engine/lanes.h"

#include <algorithm>
#include <type_traits>

// Lanes of D4 live only inside always_inline code (lanes.h).
#pragma GCC diagnostic ignored "-Wpsabi"

namespace openkrash {
namespace {

using lanes::Bc;

// --- per-mass passes over lanes of four masses -----------------------------
// Masses [i, i + W) as one lane each (W = 4 for D4, 1 for double), with the
// same IEEE operations either way (lanes.h), so the tail and a CPU without
// AVX2 give the numbers a batch would. Masses are kept as arrays of Eigen
// objects (BodyStates), which lanes gather (or, in the AVX-512VL clones,
// load and transpose); the per-mass constants and the rotation matrices
// the second pass needs are kept as one array per element
// (Model::mass_I_soa, Workspace::R_WB), read four masses at a time. In a
// prototype this made the two passes 3x cheaper than Eigen's
// one-mass-at-a-time code (21 ns -> 7.8 ns per mass).

using lanes::LoadS;
using lanes::LoadV;
using lanes::StoreV;

// R_WB from q_WB (Eigen's toRotationMatrix, operation for operation, so the
// matrices are those Eigen gives) and w_W = R_WB w_B; the load totals
// cleared for the force passes to add to (here rather than by two memsets:
// on small models their calls cost more than the stores).
template <class T, bool kT>
OPENKRASH_LANE_INLINE void Rotations(int i, const BodyStates& y, Workspace& ws) {
  const lanes::M3<T> R = lanes::RotationMatrix(lanes::LoadQ<T, kT>(y.q_WB, i));
  for (int k = 0; k < 9; ++k) lanes::StoreSoa(ws.R_WB[k].data(), i, R.m[k]);
  StoreV<kT>(ws.w_W, i, lanes::Mul(R, LoadV<T, kT>(y.w_B, i)));
  const lanes::V3<T> zero{Bc<T>(0.0), Bc<T>(0.0), Bc<T>(0.0)};
  StoreV<kT>(ws.force_W, i, zero);
  StoreV<kT>(ws.torque_W, i, zero);
}

// Newton (ground axes) and Euler (body axes, full inertia tensor), as if
// every mass were free; ComputeAccelerations then sets the kinematic ones.
template <class T, bool kT>
OPENKRASH_LANE_INLINE void NewtonEuler(int i, const Model& m, const BodyStates& y, BodyRates& f,
                                       const Workspace& ws) {
  const T inv_m = LoadS<T>(m.mass_inv_m, i);
  const lanes::V3<T> F = LoadV<T, kT>(ws.force_W, i) + LoadV<T, kT>(m.mass_lift_W, i);
  // + g_W = (0, 0, g) on every axis, as Eigen's vector sum does (x + 0
  // turns a -0 into +0).
  StoreV<kT>(f.a_W, i,
          lanes::V3<T>{inv_m * F.x + Bc<T>(0.0), inv_m * F.y + Bc<T>(0.0),
                       inv_m * F.z + Bc<T>(m.gravity)});
  lanes::M3<T> R, I, Iinv;
  for (int k = 0; k < 9; ++k) {
    R.m[k] = LoadS<T>(ws.R_WB[k], i);
    I.m[k] = LoadS<T>(m.mass_I_soa[k], i);
    Iinv.m[k] = LoadS<T>(m.mass_Iinv_soa[k], i);
  }
  const lanes::V3<T> M_B = lanes::MulT(R, LoadV<T, kT>(ws.torque_W, i));
  const lanes::V3<T> w = LoadV<T, kT>(y.w_B, i);
  StoreV<kT>(f.dw_B, i, lanes::Mul(Iinv, M_B - lanes::Cross(w, lanes::Mul(I, w))));
}

template <class T, bool kT>
OPENKRASH_LANE_INLINE void RotationsPass(const Model& m, const BodyStates& y, Workspace& ws) {
  if (m.nmass == 0) return;
  int i = 0;
  if constexpr (!std::is_same_v<T, double>)
    for (; i + lanes::kWidth <= m.nmass; i += lanes::kWidth) Rotations<T, kT>(i, y, ws);
  for (; i < m.nmass; ++i) Rotations<double, kT>(i, y, ws);
}
template <class T, bool kT>
OPENKRASH_LANE_INLINE void NewtonEulerPass(const Model& m, const BodyStates& y, BodyRates& f,
                                           const Workspace& ws) {
  if (m.nmass == 0) return;
  int i = 0;
  if constexpr (!std::is_same_v<T, double>)
    for (; i + lanes::kWidth <= m.nmass; i += lanes::kWidth) NewtonEuler<T, kT>(i, m, y, f, ws);
  for (; i < m.nmass; ++i) NewtonEuler<double, kT>(i, m, y, f, ws);
}

__attribute__((target("avx512f,avx512vl"))) void RotationsAvx512(const Model& m,
                                                                  const BodyStates& y,
                                                                  Workspace& ws) {
  RotationsPass<lanes::D4, true>(m, y, ws);
}
__attribute__((target("avx512f,avx512vl"))) void NewtonEulerAvx512(const Model& m,
                                                                    const BodyStates& y,
                                                                    BodyRates& f,
                                                                    const Workspace& ws) {
  NewtonEulerPass<lanes::D4, true>(m, y, f, ws);
}
__attribute__((target("avx2"))) void RotationsAvx2(const Model& m, const BodyStates& y,
                                                   Workspace& ws) {
  RotationsPass<lanes::D4, false>(m, y, ws);
}
__attribute__((target("avx2"))) void NewtonEulerAvx2(const Model& m, const BodyStates& y,
                                                     BodyRates& f, const Workspace& ws) {
  NewtonEulerPass<lanes::D4, false>(m, y, f, ws);
}
void RotationsSse2(const Model& m, const BodyStates& y, Workspace& ws) {
  RotationsPass<lanes::D4, false>(m, y, ws);
}
void NewtonEulerSse2(const Model& m, const BodyStates& y, BodyRates& f, const Workspace& ws) {
  NewtonEulerPass<lanes::D4, false>(m, y, f, ws);
}

}  // namespace

void ApplyKinematicMasses(const Model& m, double t, BodyStates& y) {
  for (const int i : m.mass_kinematic) {
    y.q_WB[i] = m.init_q[i];
    y.w_B[i].setZero();
    if (m.mass_kind[i] == MassKind::kFixed) {
      y.p_W[i] = m.init_p[i];
      y.v_W[i].setZero();
      continue;
    }
    // Prescribed acceleration along one axis, exactly integrated from the
    // mass's own initial velocity.
    const PrescribedLoad& pl = m.prescribed[m.mass_accel_table[i]];
    Vec3 axis = Vec3::Zero();
    axis[pl.axis] = 1.0;
    if (pl.body_frame) axis = m.init_q[i] * axis;
    y.v_W[i] = m.init_v[i] + pl.table.Integral(t) * axis;
    y.p_W[i] = m.init_p[i] + m.init_v[i] * t + pl.table.DoubleIntegral(t) * axis;
  }
}

void ComputeAccelerations(const Model& m, double t, const BodyStates& y,
                          const Histories& base, double dt, Histories& next,
                          BodyRates& f, Workspace& ws, Evaluation eval) {
  ws.time = t;
  const bool avx512 = lanes::CpuHasAvx512vl(), avx2 = lanes::CpuHasAvx2();
  if (avx512) RotationsAvx512(m, y, ws);
  else if (avx2) RotationsAvx2(m, y, ws);
  else RotationsSse2(m, y, ws);

  ComputeBeamForces(m, y, base, dt, next, ws, eval);
  ComputeSpringForces(m, t, y, base.springs, dt, next.springs, ws);

  // Power into the structure from outside: aerodynamics, lift, prescribed
  // loads, and the reaction of kinematic masses that move (their drive
  // does work).
  double power = m.aero.empty() ? 0.0 : ComputeAeroForces(m, y, ws);
  for (const PrescribedLoad& pl : m.prescribed) {
    if (pl.quantity == PrescribedLoad::Quantity::kAcceleration) continue;
    Vec3 v = Vec3::Zero();
    v[pl.axis] = pl.table.Value(t);
    if (pl.body_frame) v = ws.R(pl.mass) * v;
    if (pl.quantity == PrescribedLoad::Quantity::kForce) {
      ws.force_W[pl.mass] += v;
      power += v.dot(y.v_W[pl.mass]);
    } else {
      ws.torque_W[pl.mass] += v;
      power += v.dot(ws.w_W[pl.mass]);
    }
  }

  if (avx512) NewtonEulerAvx512(m, y, f, ws);
  else if (avx2) NewtonEulerAvx2(m, y, f, ws);
  else NewtonEulerSse2(m, y, f, ws);
  // Free masses without lift add nothing (0 . v).
  for (const int i : m.mass_with_power) {
    if (m.mass_kind[i] != MassKind::kFree) {
      // Loads the structure puts on a driven mass; minus their power is
      // the work the drive does on the structure.
      power -= ws.force_W[i].dot(y.v_W[i]);
      f.a_W[i].setZero();
      f.dw_B[i].setZero();
      if (m.mass_kind[i] == MassKind::kPrescribed) {
        const PrescribedLoad& pl = m.prescribed[m.mass_accel_table[i]];
        Vec3 axis = Vec3::Zero();
        axis[pl.axis] = 1.0;
        if (pl.body_frame) axis = m.init_q[i] * axis;
        f.a_W[i] = pl.table.Value(t) * axis;
      }
      continue;
    }
    power += m.mass_lift_W[i].dot(y.v_W[i]);
  }
  // Half model: the plane's reaction holds its masses in y, roll and yaw
  // (their body y axis is ground y, so body x and z rates are roll and
  // yaw). Zero stays zero through every integrator path and lane.
  for (const int i : m.mass_on_plane) {
    f.a_W[i].y() = 0;
    f.dw_B[i].x() = 0;
    f.dw_B[i].z() = 0;
  }
  ws.external_power = power;
}

}  // namespace openkrash
