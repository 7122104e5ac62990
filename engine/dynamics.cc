#include "engine/dynamics.h"

#include "engine/beam.h"
#include "engine/ground.h"

namespace openkrash {

void ApplyKinematicMasses(const Model& m, double t, BodyStates& y) {
  for (int i = 0; i < m.nmass; ++i) {
    if (m.mass_kind[i] == MassKind::kFree) continue;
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
  for (int i = 0; i < m.nmass; ++i) {
    ws.R_WB[i] = y.q_WB[i].toRotationMatrix();
    ws.w_W[i] = ws.R_WB[i] * y.w_B[i];
    ws.force_W[i].setZero();
    ws.torque_W[i].setZero();
  }

  ComputeBeamForces(m, y, base, dt, next, ws, eval);
  ComputeSpringForces(m, t, y, base.springs, dt, next.springs, ws);

  // Power into the structure from outside: lift, prescribed loads, and the
  // reaction of kinematic masses that move (their drive does work).
  double power = 0;
  for (const PrescribedLoad& pl : m.prescribed) {
    if (pl.quantity == PrescribedLoad::Quantity::kAcceleration) continue;
    Vec3 v = Vec3::Zero();
    v[pl.axis] = pl.table.Value(t);
    if (pl.body_frame) v = ws.R_WB[pl.mass] * v;
    if (pl.quantity == PrescribedLoad::Quantity::kForce) {
      ws.force_W[pl.mass] += v;
      power += v.dot(y.v_W[pl.mass]);
    } else {
      ws.torque_W[pl.mass] += v;
      power += v.dot(ws.w_W[pl.mass]);
    }
  }

  const Vec3 g_W(0, 0, m.gravity);
  for (int i = 0; i < m.nmass; ++i) {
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
    f.a_W[i] = m.mass_inv_m[i] * (ws.force_W[i] + m.mass_lift_W[i]) + g_W;
    const Vec3 M_B = ws.R_WB[i].transpose() * ws.torque_W[i];
    const Vec3& w = y.w_B[i];
    f.dw_B[i] = m.mass_Iinv[i] * (M_B - w.cross(m.mass_I[i] * w));
  }
  ws.external_power = power;
}

}  // namespace openkrash
