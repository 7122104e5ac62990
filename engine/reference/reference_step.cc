// The reference step (reference_step.h): plain Eigen, one mass and one beam
// at a time, every formula as docs/method.md and docs/beams.md state it.
#include "engine/reference/reference_step.h"

#include <Eigen/Geometry>
#include <cmath>
#include <utility>

#include "engine/beam.h"
#include "engine/ground.h"
#include "engine/nonlinear_beam.h"

namespace openkrash::reference {
namespace {

// Rotation vector θ of a unit quaternion (the shorter way round): q =
// exp(θ/2) as a quaternion, |θ| <= π.
Vec3 RotationVector(const Quat& q) {
  const Eigen::AngleAxisd aa(q);  // Eigen takes the angle in [0, π]
  return aa.angle() * aa.axis();
}

// exp of a rotation vector as a unit quaternion.
Quat FromRotationVector(const Vec3& v) {
  const double a = v.norm();
  if (a == 0) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(a, v / a));
}

// q̇ = ½ q ⊗ (0, w_B), as four coefficients (x, y, z, w: Eigen's order).
Eigen::Vector4d QuatRate(const Quat& q, const Vec3& w_B) {
  const Quat r = q * Quat(0, w_B.x(), w_B.y(), w_B.z());
  return 0.5 * r.coeffs();
}

Quat Normalized(const Eigen::Vector4d& c) {
  Quat q;
  q.coeffs() = c / c.norm();
  return q;
}

// The inverse of SO(3)'s left Jacobian applied to x, J⁻¹(θ) x (sign -1),
// or its transpose J⁻ᵀ(θ) x (sign +1) (docs/beams.md):
//     J⁻¹(θ) = I - ½ θ^ + β θ^²,   β = (1 - (θ/2) cot(θ/2)) / θ².
// β's closed form loses digits as θ -> 0 (1/12 - the rest): below 0.01 the
// series 1/12 + θ²/720 is exact to 1e-10 of β, and β enters multiplied by
// θ², so the error in J x is below 1e-14 of x.
Vec3 TangentInverse(const Vec3& th, const Vec3& x, double sign) {
  const double t2 = th.squaredNorm();
  double beta;
  if (t2 < 1e-4) {
    beta = 1.0 / 12 + t2 / 720;
  } else {
    const double t = std::sqrt(t2);
    beta = (1 - 0.5 * t / std::tan(0.5 * t)) / t2;
  }
  return x + sign * 0.5 * th.cross(x) + beta * th.cross(th.cross(x));
}

// Fixed masses stay where they started (prescribed motions: not covered).
void HoldFixedMasses(const Model& m, BodyStates& y) {
  for (int i = 0; i < m.nmass; ++i) {
    if (m.mass_kind[i] != MassKind::kFixed) continue;
    y.p_W[i] = m.init_p[i];
    y.q_WB[i] = m.init_q[i];
    y.v_W[i].setZero();
    y.w_B[i].setZero();
  }
}

}  // namespace

bool Covers(const Model& m, std::string* why) {
  auto no = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (m.integrator != Integrator::kKrash) return no("the verlet integrator");
  if (!m.prescribed.empty()) return no("prescribed motions or loads");
  if (!m.aero.empty()) return no("aerodynamic surfaces");
  if (!m.mass_on_plane.empty()) return no("a half model");
  for (int i = 0; i < m.nmass; ++i) {
    if (m.mass_kind[i] == MassKind::kPrescribed) return no("a prescribed mass");
    if (m.mass_lift_W[i].squaredNorm() != 0) return no("lift");
  }
  return true;
}

namespace {

using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat7 = Eigen::Matrix<double, 7, 7, Eigen::RowMajor>;

// Where beam b is at kinematics y: the chord, the co-rotating frame E, the
// seven coordinates q and their rates, and what the node loads need.
struct BeamPose {
  Vec3 r_i, r_j, ex, xm, r_v;
  double L = 0, qs2 = 0, c1 = 0;
  Mat3 R_WE;
  Vec3 th_i, th_j;
  BeamVec q, qd;
};

BeamPose PoseOf(const Model& m, int b, const BodyStates& y) {
  const int a = m.beam_mass_i[b], c = m.beam_mass_j[b];
  const BeamConstants bc = GetBeamConstants(m, b);
  const Mat3 Ra = y.q_WB[a].toRotationMatrix(), Rc = y.q_WB[c].toRotationMatrix();
  const Vec3 w_a = Ra * y.w_B[a], w_c = Rc * y.w_B[c];  // ground axes

  // Where the nodes are: the chord from node i to node j.
  const Vec3 r_i = Ra * bc.r_i, r_j = Rc * bc.r_j;
  const Vec3 chord = (y.p_W[c] + r_j) - (y.p_W[a] + r_i);
  const double L = chord.norm();
  const Vec3 ex = chord / L;

  // The end frames, the mean frame M (the two on the same side of the
  // quaternion sphere), and the co-rotating frame E = A M, A the shortest
  // arc that turns M's x axis onto the chord.
  const Quat qi = y.q_WB[a] * bc.q_iE0;
  Quat qj = y.q_WB[c] * bc.q_jE0;
  if (qi.dot(qj) < 0) qj.coeffs() = -qj.coeffs();
  const Eigen::Vector4d qs = qi.coeffs() + qj.coeffs();
  const Quat M = Normalized(qs);
  const Vec3 xm = M * Vec3::UnitX();
  const Quat E = (Quat::FromTwoVectors(xm, ex) * M).normalized();
  const Mat3 R_WE = E.toRotationMatrix();

  // Generalised coordinates: stretch and the end rotations relative to E.
  const Vec3 th_i = RotationVector(E.conjugate() * qi);
  const Vec3 th_j = RotationVector(E.conjugate() * qj);
  BeamVec q;
  q[0] = L - bc.L0;
  for (int k = 0; k < 3; ++k) q[1 + k] = th_i[k], q[4 + k] = th_j[k];

  // Their rates. E's angular velocity: ω_E = ex × ėx + s_E ex with the spin
  //   s_E = (ω_M·(xm + ex) - (xm × ex)·ėx) / (1 + xm·ex),
  //   ω_M = (ω_i + ω_j)/2 + (ω_i - ω_j) × r_v / |qs|²,  r = qi qj*.
  const Vec3 v_rel = (y.v_W[c] + w_c.cross(r_j)) - (y.v_W[a] + w_a.cross(r_i));
  const Vec3 ex_dot = (v_rel - ex.dot(v_rel) * ex) / L;
  const Vec3 r_v = (qi * qj.conjugate()).vec();
  const double qs2 = qs.squaredNorm();
  const Vec3 w_M = 0.5 * (w_a + w_c) + (w_a - w_c).cross(r_v) / qs2;
  const double c1 = 1 + xm.dot(ex);
  const double s_E = (w_M.dot(xm + ex) - xm.cross(ex).dot(ex_dot)) / c1;
  const Vec3 w_E = ex.cross(ex_dot) + s_E * ex;
  BeamVec qd;
  qd[0] = ex.dot(v_rel);
  const Vec3 dth_i = TangentInverse(th_i, R_WE.transpose() * (w_a - w_E), -1);
  const Vec3 dth_j = TangentInverse(th_j, R_WE.transpose() * (w_c - w_E), -1);
  for (int k = 0; k < 3; ++k) qd[1 + k] = dth_i[k], qd[4 + k] = dth_j[k];

  BeamPose p;
  p.r_i = r_i, p.r_j = r_j, p.ex = ex, p.xm = xm, p.r_v = r_v;
  p.L = L, p.qs2 = qs2, p.c1 = c1;
  p.R_WE = R_WE;
  p.th_i = th_i, p.th_j = th_j;
  p.q = q, p.qd = qd;
  return p;
}

// The node loads of generalised forces g (elastic) and gd (damping) at pose p.
struct BeamLoads {
  Vec3 F_j, M_i, M_j;
};

BeamLoads LoadsOf(const BeamPose& p, const Vec7& gt) {
  // Node loads by virtual work (docs/beams.md): end moments J⁻ᵀ(θ) g in
  // ground axes, their sum S, and the frame's spin terms (σ = S·ex) so the
  // loads' power is exactly g·q̇.
  const Vec3 Mi = p.R_WE * TangentInverse(p.th_i, gt.segment<3>(1), +1);
  const Vec3 Mj = p.R_WE * TangentInverse(p.th_j, gt.segment<3>(4), +1);
  const Vec3 S = Mi + Mj;
  const double sigma = S.dot(p.ex);
  const Vec3 u = p.xm + p.ex;
  const Vec3 twist = p.r_v.cross(u) / p.qs2;
  const Vec3 spin_i = (0.5 * u + twist) / p.c1, spin_j = (0.5 * u - twist) / p.c1;
  const Vec3 chord_spin = p.xm.cross(p.ex) / (p.c1 * p.L);
  BeamLoads r;
  r.F_j = -gt[0] * p.ex + S.cross(p.ex) / p.L - sigma * chord_spin;
  r.M_j = p.r_j.cross(r.F_j) - (Mj - sigma * spin_j);
  r.M_i = -p.r_i.cross(r.F_j) - (Mi - sigma * spin_i);
  return r;
}

// The 7×7 stiffness on q of axial ka, torsion kt and the bending blocks
// {a, b, c} about y (on θi_y, θj_y) and about z (docs/beams.md).
Mat7 StiffnessOf(double ka, double kt, const double* ky, const double* kz) {
  Mat7 K = Mat7::Zero();
  K(0, 0) = ka;
  K(1, 1) = K(4, 4) = kt;
  K(1, 4) = K(4, 1) = -kt;
  K(2, 2) = ky[0], K(2, 5) = K(5, 2) = ky[1], K(5, 5) = ky[2];
  K(3, 3) = kz[0], K(3, 6) = K(6, 3) = kz[1], K(6, 6) = kz[2];
  return K;
}

// Damping coefficient per generalised coordinate from the four per block.
Vec7 DampingOf(const double* cd) {
  Vec7 c;
  c << cd[0], cd[1], cd[2], cd[3], cd[1], cd[2], cd[3];
  return c;
}

}  // namespace

LinearBeamResult LinearBeam(const Model& m, int b, const BodyStates& y, const BeamState& s0) {
  const BeamConstants bc = GetBeamConstants(m, b);
  const BeamPose p = PoseOf(m, b, y);
  const BeamVec& q = p.q;
  const BeamVec& qd = p.qd;

  // Elastic force, incremental (beam.h): g = g0 + K Δq with K the beam's
  // 7×7 stiffness (bending blocks condensed for its end fixity); damping
  // proportional to each block's stiffness, g_d = c K q̇ with c per block
  // (axial, torsion, bending about y, about z).
  const Mat7 K = StiffnessOf(bc.ka, bc.kt, bc.ky.data(), bc.kz.data());
  const Vec7 q_v = Eigen::Map<const Vec7>(q.data());
  const Vec7 q0 = Eigen::Map<const Vec7>(s0.q.data());
  const Vec7 g0 = Eigen::Map<const Vec7>(s0.g.data());
  const Vec7 qd_v = Eigen::Map<const Vec7>(qd.data());
  const Vec7 dq = q_v - q0;
  const Vec7 g = g0 + K * dq;
  const Vec7 gd = DampingOf(bc.cd.data()).cwiseProduct(K * qd_v);
  const Vec7 gt = g + gd;
  const BeamLoads l = LoadsOf(p, gt);
  LinearBeamResult r;
  r.F_j = l.F_j, r.M_i = l.M_i, r.M_j = l.M_j;

  // History: the trapezoid on the work of g, the damping power, the peaks
  // of the total loads.
  r.next = s0;
  for (int k = 0; k < kBeamQ; ++k) r.next.q[k] = q[k], r.next.g[k] = g[k];
  r.next.strain_work = s0.strain_work + 0.5 * (g0 + g).dot(dq);
  const double P = gd.dot(qd_v);
  r.next.damping_work = s0.damping_work;  // + the trapezoid, in Accelerations (needs dt)
  r.next.damping_power = P;
  r.next.peak_axial = std::max(s0.peak_axial, std::abs(gt[0]));
  const double mi2 = gt[2] * gt[2] + gt[3] * gt[3], mj2 = gt[5] * gt[5] + gt[6] * gt[6];
  r.next.peak_moment2 = std::max(s0.peak_moment2, std::max(mi2, mj2));
  return r;
}

void NonlinearBeams(const Model& m, const BodyStates& y, const Histories& base, double dt,
                    Histories& next, Workspace& ws) {
  for (int b : m.beam_nonlinear_ids) {
    if (nonlinear_beam::CarryRuptured(m, b, base, next, ws)) continue;
    // Where the beam is: this file's own kinematics.
    const BeamPose p = PoseOf(m, b, y);
    // The Figure-6 update, governors, hinges and rupture: the engine's
    // statement of the rules (beam.cc), shared.
    const BeamConstants bc = GetBeamConstants(m, b);
    beam_kernel::LinearInput<double> fixed, li;
    fixed.ka = bc.ka, fixed.kt = bc.kt;
    for (int k = 0; k < 3; ++k) fixed.ky[k] = bc.ky[k], fixed.kz[k] = bc.kz[k];
    for (int k = 0; k < 4; ++k) fixed.cd[k] = bc.cd[k];
    if (!nonlinear_beam::UpdateLane(m, b, fixed, p.q, p.L, base, next, ws, li)) continue;
    // Its loads: the elastic force g the update found, damping c K_t q̇ on
    // the tangent stiffness, node loads by virtual work, as for a linear beam.
    const Mat7 Kt = StiffnessOf(li.ka, li.kt, li.ky, li.kz);
    const Vec7 g = Eigen::Map<const Vec7>(li.g0);
    const Vec7 qd_v = Eigen::Map<const Vec7>(p.qd.data());
    const Vec7 gd = DampingOf(li.cd).cwiseProduct(Kt * qd_v);
    const BeamLoads l = LoadsOf(p, g + gd);
    const int a = m.beam_mass_i[b], c = m.beam_mass_j[b];
    ws.force_W[c] += l.F_j;
    ws.force_W[a] -= l.F_j;
    ws.torque_W[c] += l.M_j;
    ws.torque_W[a] += l.M_i;
    BeamVec gv, gdv;
    for (int k = 0; k < kBeamQ; ++k) gv[k] = g[k], gdv[k] = gd[k];
    nonlinear_beam::BookLane(m, b, gv, gdv, p.L, gd.dot(qd_v), dt, base, next, ws);
  }
}

void Accelerations(const Model& m, double t, const BodyStates& y, const Histories& base,
                   double dt, bool commit, Histories& next, BodyRates& f, Workspace& ws) {
  // Rotation matrices and ground-axes rates, which the spring and nonlinear
  // beam functions read; the load totals from zero.
  ws.time = t;
  for (int i = 0; i < m.nmass; ++i) {
    const Mat3 R = y.q_WB[i].toRotationMatrix();
    ws.SetR(i, R);
    ws.w_W[i] = R * y.w_B[i];
    ws.force_W[i].setZero();
    ws.torque_W[i].setZero();
  }
  // Linear beams in model order (the engine's order of the sums too).
  for (int b = 0; b < m.nbeam; ++b) {
    if (m.beam_nonlinear[b]) continue;
    const BeamState s0 = GetBeamHistory(m, base, b);
    LinearBeamResult r = LinearBeam(m, b, y, s0);
    const int a = m.beam_mass_i[b], c = m.beam_mass_j[b];
    ws.force_W[c] += r.F_j;
    ws.force_W[a] -= r.F_j;
    ws.torque_W[c] += r.M_j;
    ws.torque_W[a] += r.M_i;
    if (commit) {
      r.next.damping_work = s0.damping_work + 0.5 * (s0.damping_power + r.next.damping_power) * dt;
      SetBeamHistory(m, next, b, r.next);
    }
  }
  NonlinearBeams(m, y, base, dt, next, ws);
  ComputeSpringForces(m, t, y, base.springs, dt, next.springs, ws);

  // Newton in ground axes, Euler in body axes (dynamics.h):
  //     m a_W = F_W + m g ẑ,    I ẇ_B = M_B - w_B × I w_B.
  for (int i = 0; i < m.nmass; ++i) {
    if (m.mass_kind[i] != MassKind::kFree) {
      f.a_W[i].setZero();
      f.dw_B[i].setZero();
      continue;
    }
    f.a_W[i] = ws.force_W[i] / m.mass_m[i] + Vec3(0, 0, m.gravity);
    const Mat3& I = m.mass_I[i];
    const Vec3& w = y.w_B[i];
    const Vec3 M_B = ws.R(i).transpose() * ws.torque_W[i];
    f.dw_B[i] = I.ldlt().solve(M_B - w.cross(I * w));
  }
  ws.external_power = 0;  // nothing outside does work on a covered model
}

void StepKrash(const Model& m, State& s, Workspace& ws) {
  const double h = m.dt;
  const int n = m.nmass;
  const double t1 = s.t + h;
  BodyStates& yp = ws.y_trial;
  BodyRates& fp = ws.f_trial;

  // Self-start (docs/method.md): without u(t - Δt), step back by Taylor,
  // with the jerk from one trial evaluation at the Euler point.
  if (!s.has_prev) {
    for (int i = 0; i < n; ++i) {
      yp.p_W[i] = s.y.p_W[i] + h * s.y.v_W[i];
      yp.v_W[i] = s.y.v_W[i] + h * s.f.a_W[i];
      yp.q_WB[i] = s.y.q_WB[i] * FromRotationVector(h * s.y.w_B[i]);
      yp.w_B[i] = s.y.w_B[i] + h * s.f.dw_B[i];
    }
    HoldFixedMasses(m, yp);
    Accelerations(m, t1, yp, s.h, h, false, ws.h_trial, fp, ws);
    for (int i = 0; i < n; ++i) {
      const Vec3 jerk_h = fp.a_W[i] - s.f.a_W[i];  // ȧ Δt
      const Vec3 djerk_h = fp.dw_B[i] - s.f.dw_B[i];
      s.y_prev.p_W[i] = s.y.p_W[i] - h * s.y.v_W[i] + 0.5 * h * h * s.f.a_W[i];
      s.y_prev.v_W[i] = s.y.v_W[i] - h * s.f.a_W[i] + 0.5 * h * jerk_h;
      s.y_prev.q_WB[i] =
          s.y.q_WB[i] * FromRotationVector(-h * s.y.w_B[i] + 0.5 * h * h * s.f.dw_B[i]);
      s.y_prev.w_B[i] = s.y.w_B[i] - h * s.f.dw_B[i] + 0.5 * h * djerk_h;
    }
  }

  // Predictor (leapfrog): u_p = u(t - Δt) + 2Δt u̇(t).
  for (int i = 0; i < n; ++i) {
    yp.p_W[i] = s.y_prev.p_W[i] + 2 * h * s.y.v_W[i];
    yp.v_W[i] = s.y_prev.v_W[i] + 2 * h * s.f.a_W[i];
    yp.w_B[i] = s.y_prev.w_B[i] + 2 * h * s.f.dw_B[i];
    yp.q_WB[i] = Normalized(s.y_prev.q_WB[i].coeffs() + 2 * h * QuatRate(s.y.q_WB[i], s.y.w_B[i]));
  }
  HoldFixedMasses(m, yp);
  Accelerations(m, t1, yp, s.h, h, false, ws.h_trial, fp, ws);

  // Corrector (trapezoid) and the blend u(t + Δt) = 0.8 u_c + 0.2 u_p.
  BodyStates yn = s.y;
  for (int i = 0; i < n; ++i) {
    const Vec3 pc = s.y.p_W[i] + 0.5 * h * (yp.v_W[i] + s.y.v_W[i]);
    const Vec3 vc = s.y.v_W[i] + 0.5 * h * (fp.a_W[i] + s.f.a_W[i]);
    const Vec3 wc = s.y.w_B[i] + 0.5 * h * (fp.dw_B[i] + s.f.dw_B[i]);
    const Eigen::Vector4d qc =
        s.y.q_WB[i].coeffs() +
        0.5 * h * (QuatRate(yp.q_WB[i], yp.w_B[i]) + QuatRate(s.y.q_WB[i], s.y.w_B[i]));
    yn.p_W[i] = 0.8 * pc + 0.2 * yp.p_W[i];
    yn.v_W[i] = 0.8 * vc + 0.2 * yp.v_W[i];
    yn.w_B[i] = 0.8 * wc + 0.2 * yp.w_B[i];
    yn.q_WB[i] = Normalized(0.8 * qc + 0.2 * yp.q_WB[i].coeffs());
  }
  HoldFixedMasses(m, yn);
  s.y_prev = std::move(s.y);
  s.y = std::move(yn);
  s.has_prev = true;

  // The committed evaluation at the new state; its histories are the
  // state's, and the external work grows by the trapezoid.
  Accelerations(m, t1, s.y, s.h, h, true, ws.h_trial, s.f, ws);
  std::swap(s.h, ws.h_trial);
  s.work_external += 0.5 * (s.external_power + ws.external_power) * h;
  s.external_power = ws.external_power;
  s.t = static_cast<double>(s.step + 1) * h;
  ++s.step;
}

}  // namespace openkrash::reference
