#pragma once
// The beam kernel of beam.h, written once over a lane type T (simd/lanes.h):
// T = double evaluates one beam, T = lanes::D4 four at a time. Two parts:
//   BeamPoseT    where the beam is: node offsets, chord, co-rotating frame
//                E, the seven coordinates q and their rates (every beam);
//   LinearLoadsT the linear incremental force g + K Δq, stiffness-
//                proportional damping and the node loads (linear beams;
//                nonlinear beams pass their own force as g0 with Δq = 0,
//                nonlinear_beam_lanes.h).
// Plain structs, no Eigen: everything inlines into the batch loop, which
// is what lets the compiler keep the four beams in vector registers.
// The only branches that depend on data, the shortest-arc degenerate case
// and the large-angle rotation log, go to scalar code per lane, through
// the same formulas, so a batch result equals the one-beam result bit for
// bit.
#include <cmath>

#include "engine/simd/lane_vec.h"
#include "engine/simd/lanes.h"
#include "engine/math.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace openkrash::beam_kernel {

using lanes::Sqrt;
using lanes::Bc;
using lanes::Where;

using lanes::M3;
using lanes::Q4;
using lanes::V3;

// Rotation vector of a unit quaternion: QuatLog (math.h), lane by lane.
// Small angles use its series on all lanes at once; a lane past the
// series' range is recomputed by QuatLog itself.
OPENKRASH_LANE_INLINE V3<double> Log(const Q4<double>& q) {
  const Vec3 r = QuatLog(Quat(q.w, q.x, q.y, q.z));
  return {r.x(), r.y(), r.z()};
}
OPENKRASH_LANE_INLINE V3<lanes::D4> Log(const Q4<lanes::D4>& q) {
  using lanes::D4;
  const D4 sign = Where(q.w < 0, lanes::Splat(-1.0), lanes::Splat(1.0));
  const D4 w = sign * q.w, x = sign * q.x, y = sign * q.y, z = sign * q.z;
  const D4 s2 = x * x + y * y + z * z;
  const D4 iw = 1.0 / w;
  const D4 x2 = s2 * (iw * iw);
  const D4 f = 1.0 - x2 * (1.0 / 3 - x2 * (1.0 / 5 - x2 * (1.0 / 7 - x2 * (1.0 / 9))));
  const D4 k = (2.0 * f) * iw;
  V3<D4> r{k * x, k * y, k * z};
  // The same test as QuatLog's, operation for operation, so a lane takes
  // the branch the scalar code would.
  const lanes::M4 small = s2 < (0.0025 * w) * w;
  if (!lanes::All(small)) {
    for (int l = 0; l < lanes::kWidth; ++l) {
      if (small[l]) continue;
      const V3<double> rl = Log(Q4<double>{q.w[l], q.x[l], q.y[l], q.z[l]});
      r.x[l] = rl.x, r.y[l] = rl.y, r.z[l] = rl.z;
    }
  }
  return r;
}

// The tangent of the rotation-vector map (docs/beams.md). For an end
// rotation Q = exp(θ^) relative to the beam frame whose angular velocity,
// relative to that frame, is Ω (Q̇ = Ω^ Q), θ̇ = J⁻¹(θ) Ω with
//     J⁻¹(θ) = I - ½ θ^ + β θ^²,   β = (1 - (θ/2) cot(θ/2)) / θ²,
// the inverse of SO(3)'s left Jacobian. A generalised end moment g (the
// force conjugate to θ) is then the physical moment J⁻ᵀ(θ) g about the
// end: only so is the power of the node loads that of g·θ̇, and a beam
// conserves energy at any twist (Battini & Pacoste, Comput. Methods Appl.
// Mech. Engrg. 191 (2002), the T_s⁻¹ of their co-rotational element).
// Small angles (θ < 0.1, the common case) take the series
// β = 1/12 + θ²/720 + θ⁴/30240 + θ⁶/1209600 (first omitted term θ⁸/47900160,
// below 1e-16 of β there); larger ones the closed form, lane by lane.
OPENKRASH_LANE_INLINE double TangentBetaLarge(double th2) {
  const double th = std::sqrt(th2);
  return (1.0 - (0.5 * th) / std::tan(0.5 * th)) / th2;
}
template <class T>
OPENKRASH_LANE_INLINE T TangentBetaSeries(const T& th2) {
  return 1.0 / 12 + th2 * (1.0 / 720 + th2 * (1.0 / 30240 + th2 * (1.0 / 1209600)));
}
OPENKRASH_LANE_INLINE double TangentBeta(double th2) {
  return th2 < 0.01 ? TangentBetaSeries(th2) : TangentBetaLarge(th2);
}
OPENKRASH_LANE_INLINE lanes::D4 TangentBeta(const lanes::D4& th2) {
  lanes::D4 b = TangentBetaSeries(th2);
  const lanes::M4 small = th2 < 0.01;
  if (!lanes::All(small)) {
    for (int l = 0; l < lanes::kWidth; ++l)
      if (!small[l]) b[l] = TangentBetaLarge(th2[l]);
  }
  return b;
}
// J⁻¹(θ) x (half_sign -0.5) and J⁻ᵀ(θ) x (half_sign +0.5): θ^ is
// antisymmetric and θ^² symmetric, so the two differ only in the sign of
// the ½ θ × x term.
template <class T>
OPENKRASH_LANE_INLINE V3<T> TangentInv(const V3<T>& th, const T& beta, const V3<T>& x,
                                       double half_sign) {
  const T th2 = Dot(th, th);
  const V3<T> txx = Cross(th, x);
  const V3<T> ttx = Scale(Dot(th, x), th) - Scale(th2, x);  // θ × (θ × x)
  return x + Scale(Bc<T>(half_sign), txx) + Scale(beta, ttx);
}

// What the pose needs of the two end masses and of the beam.
template <class T>
struct PoseInput {
  M3<T> R_a, R_b;             // body rotation matrices
  V3<T> p_a, p_b, v_a, v_b;   // c.g. position and velocity
  V3<T> w_a, w_b;             // angular velocity, ground axes
  Q4<T> q_a, q_b;             // attitudes
  V3<T> r_iB, r_jB;           // node offsets, body axes
  Q4<T> q_iE0, q_jE0;         // beam frame at the ends, body axes
  T L0;
};

template <class T>
struct Pose {
  V3<T> r_i, r_j;  // node offsets from the c.g.s, ground axes
  V3<T> ex;        // unit chord i → j
  T L;
  M3<T> R_WE;      // co-rotating frame
  T q[7], qd[7];
  // The frame's spin about the chord is spin_a·ω_a + spin_b·ω_b -
  // chord_spin·v_rel (BeamPoseT); the node loads carry the same vectors.
  V3<T> spin_a, spin_b, chord_spin;
  T beta_i, beta_j;  // TangentBeta of the two end rotations
};

// Shortest arc turning unit xm onto unit ex, times qm, for a lane where
// the two are opposite (the arc's axis is then arbitrary): math.h's.
OPENKRASH_LANE_INLINE Q4<double> ArcOppositeTimes(const V3<double>& xm, const V3<double>& ex,
                                                  const Q4<double>& qm) {
  const Quat a = ShortestArc(Vec3(xm.x, xm.y, xm.z), Vec3(ex.x, ex.y, ex.z));
  const Quat r = a * Quat(qm.w, qm.x, qm.y, qm.z);
  return {r.w(), r.x(), r.y(), r.z()};
}

// The arc is well defined unless xm and ex are (nearly) opposite.
OPENKRASH_LANE_INLINE bool ArcRegular(double c) { return c > -1.0 + 1e-12; }
OPENKRASH_LANE_INLINE lanes::M4 ArcRegular(lanes::D4 c) { return c > -1.0 + 1e-12; }

// qs: the mean frame, not normalized; the patch normalizes it.
// There the frame's spin has no derivative either: such a lane takes the
// mean of the two end spins about the chord (spin_a = spin_b = ex/2).
template <class T>
OPENKRASH_LANE_INLINE void PatchOppositeArc(const V3<T>& xm, const V3<T>& ex, const Q4<T>& qs,
                                            const T& c, Q4<T>& qE, Q4<T>& qa, Pose<T>& p) {
  const auto regular = ArcRegular(c);
  if (lanes::All(regular)) return;
  for (int l = 0; l < lanes::Width<T>::value; ++l) {
    if (lanes::At(c, l) > -1.0 + 1e-12) continue;
    using lanes::At;
    At(p.spin_a.x, l) = At(p.spin_b.x, l) = 0.5 * At(ex.x, l);
    At(p.spin_a.y, l) = At(p.spin_b.y, l) = 0.5 * At(ex.y, l);
    At(p.spin_a.z, l) = At(p.spin_b.z, l) = 0.5 * At(ex.z, l);
    At(p.chord_spin.x, l) = At(p.chord_spin.y, l) = At(p.chord_spin.z, l) = 0.0;
    const Q4<double> r = ArcOppositeTimes({At(xm.x, l), At(xm.y, l), At(xm.z, l)},
                                          {At(ex.x, l), At(ex.y, l), At(ex.z, l)},
                                          Normalized(Q4<double>{At(qs.w, l), At(qs.x, l),
                                                                At(qs.y, l), At(qs.z, l)}));
    At(qE.w, l) = r.w, At(qE.x, l) = r.x, At(qE.y, l) = r.y, At(qE.z, l) = r.z;
    At(qa.w, l) = r.w, At(qa.x, l) = r.x, At(qa.y, l) = r.y, At(qa.z, l) = r.z;
  }
}

template <class T>
OPENKRASH_LANE_INLINE void BeamPoseT(const PoseInput<T>& in, Pose<T>& p) {
  p.r_i = Mul(in.R_a, in.r_iB);
  p.r_j = Mul(in.R_b, in.r_jB);
  const V3<T> chord = (in.p_b + p.r_j) - (in.p_a + p.r_i);
  const T L = Sqrt(Dot(chord, chord));
  const T inv_L = 1.0 / L;
  const V3<T> ex = Scale(inv_L, chord);
  p.L = L;
  p.ex = ex;

  // Co-rotating frame: mean of the end frames, turned so x is the chord.
  const Q4<T> qi = Mul(in.q_a, in.q_iE0);
  Q4<T> qj = Mul(in.q_b, in.q_jE0);
  const T dij = qi.w * qj.w + qi.x * qj.x + qi.y * qj.y + qi.z * qj.z;
  const T sj = Where(dij < 0, Bc<T>(-1.0), Bc<T>(1.0));
  qj = {sj * qj.w, sj * qj.x, sj * qj.y, sj * qj.z};
  // The mean frame qs = qi + qj, not normalized (|qs|² = 2 + 2 dij is in
  // [2, 4]): its x axis needs only 1/|qs|², one division and no root.
  const Q4<T> qs{qi.w + qj.w, qi.x + qj.x, qi.y + qj.y, qi.z + qj.z};
  const T n2 = qs.w * qs.w + qs.x * qs.x + qs.y * qs.y + qs.z * qs.z;
  const T in2 = 1.0 / n2;
  // x axis of the mean frame, and the shortest arc that turns it onto ex.
  const V3<T> xm{(qs.w * qs.w + qs.x * qs.x - qs.y * qs.y - qs.z * qs.z) * in2,
                 2.0 * (qs.x * qs.y + qs.w * qs.z) * in2, 2.0 * (qs.x * qs.z - qs.w * qs.y) * in2};
  const T c = Dot(xm, ex);
  const V3<T> v = Cross(xm, ex);
  const T c1 = 1.0 + c;
  // qa = (c1, v) ⊗ qs is the beam frame times |(c1, v)| |qs|; qE the frame
  // itself. The end rotations below are logs, which do not depend on the
  // scale of the quaternion (QuatLog uses only s/w and the direction of
  // the vector part), so they take qa and do not wait for the root and
  // division of the normalization: those are off the kernel's critical
  // path, which on small models sets the cost of a step.
  Q4<T> qa = Mul(Q4<T>{c1, v.x, v.y, v.z}, qs);
  const T na = 1.0 / Sqrt(n2 * (c1 * c1 + Dot(v, v)));
  Q4<T> qE{na * qa.w, na * qa.x, na * qa.y, na * qa.z};

  // The frame's angular velocity, exactly (docs/beams.md): E = A M with M
  // the mean frame qs/|qs| and A the shortest arc from xm onto ex. M turns
  // at ω_M = (ω_a + ω_b)/2 + (ω_a - ω_b) × r_v / |qs|², r = qi qj* (r_v its
  // vector part); E's x axis is the chord, so ω_E = ex × ėx + s_E ex with
  //   s_E = (ω_M·(xm + ex) - (xm × ex)·ėx) / (1 + xm·ex)
  //       = spin_a·ω_a + spin_b·ω_b - chord_spin·v_rel.
  // (For small relative rotations spin_a = spin_b = ex/2 and chord_spin = 0.)
  const V3<T> rv = Scale(qj.w, V3<T>{qi.x, qi.y, qi.z}) - Scale(qi.w, V3<T>{qj.x, qj.y, qj.z}) -
                   Cross(V3<T>{qi.x, qi.y, qi.z}, V3<T>{qj.x, qj.y, qj.z});
  const V3<T> u = xm + ex;
  const T inv_c1 = 1.0 / c1;
  const V3<T> half_u = Scale(Bc<T>(0.5), u);
  const V3<T> twist = Scale(in2, Cross(rv, u));
  p.spin_a = Scale(inv_c1, half_u + twist);
  p.spin_b = Scale(inv_c1, half_u - twist);
  p.chord_spin = Scale(inv_c1 * inv_L, v);
  PatchOppositeArc(xm, ex, qs, c, qE, qa, p);

  const T xx = qE.x * qE.x, yy = qE.y * qE.y, zz = qE.z * qE.z;
  const T xy = qE.x * qE.y, xz = qE.x * qE.z, yz = qE.y * qE.z;
  const T wx = qE.w * qE.x, wy = qE.w * qE.y, wz = qE.w * qE.z;
  M3<T>& R = p.R_WE;
  R.m[0] = 1.0 - 2.0 * (yy + zz), R.m[1] = 2.0 * (xy - wz), R.m[2] = 2.0 * (xz + wy);
  R.m[3] = 2.0 * (xy + wz), R.m[4] = 1.0 - 2.0 * (xx + zz), R.m[5] = 2.0 * (yz - wx);
  R.m[6] = 2.0 * (xz - wy), R.m[7] = 2.0 * (yz + wx), R.m[8] = 1.0 - 2.0 * (xx + yy);
  const V3<T> th_i = Log(ConjMul(qa, qi));
  const V3<T> th_j = Log(ConjMul(qa, qj));
  p.q[0] = L - in.L0;
  p.q[1] = th_i.x, p.q[2] = th_i.y, p.q[3] = th_i.z;
  p.q[4] = th_j.x, p.q[5] = th_j.y, p.q[6] = th_j.z;
  p.beta_i = TangentBeta(Dot(th_i, th_i));
  p.beta_j = TangentBeta(Dot(th_j, th_j));

  // Rates of q from the end velocities, rigid motion removed: the ends'
  // angular velocities relative to E, through the tangent of the log.
  const V3<T> v_rel = (in.v_b + Cross(in.w_b, p.r_j)) - (in.v_a + Cross(in.w_a, p.r_i));
  const V3<T> edot = Scale(inv_L, v_rel - Scale(Dot(ex, v_rel), ex));
  const T s_E = Dot(p.spin_a, in.w_a) + Dot(p.spin_b, in.w_b) - Dot(p.chord_spin, v_rel);
  const V3<T> w_E = Cross(ex, edot) + Scale(s_E, ex);
  const V3<T> dth_i = TangentInv(th_i, p.beta_i, MulT(R, in.w_a - w_E), -0.5);
  const V3<T> dth_j = TangentInv(th_j, p.beta_j, MulT(R, in.w_b - w_E), -0.5);
  p.qd[0] = Dot(ex, v_rel);
  p.qd[1] = dth_i.x, p.qd[2] = dth_i.y, p.qd[3] = dth_i.z;
  p.qd[4] = dth_j.x, p.qd[5] = dth_j.y, p.qd[6] = dth_j.z;
}

// A linear beam's stiffness (bending blocks condensed for its end fixity)
// and damping coefficients, and its committed forces.
template <class T>
struct LinearInput {
  T ka, kt, ky[3], kz[3], cd[4];
  T q0[7], g0[7];
};

template <class T>
struct LinearLoads {
  T g[7], gd[7];        // elastic and damping generalised forces
  V3<T> F_j;            // force on node j (node i gets -F_j)
  V3<T> M_a, M_b;       // moments on the two masses about their c.g.s
  T dW, P;              // ½(g0 + g)·Δq and damping power gd·q̇
};

// Also the work terms dW and P, which only a committed evaluation keeps: a
// trial one computes them too, so both run one copy of the kernel (half
// the code, which on small models is worth more than the 14 products).
template <class T>
OPENKRASH_LANE_INLINE void LinearLoadsT(const Pose<T>& p, const LinearInput<T>& in,
                                        LinearLoads<T>& out) {
  T dq[7];
  for (int k = 0; k < 7; ++k) dq[k] = p.q[k] - in.q0[k];
  T* g = out.g;
  for (int k = 0; k < 7; ++k) g[k] = in.g0[k];
  // Elastic force, incremental: g ← g + K Δq.
  g[0] += in.ka * dq[0];
  const T dtw = dq[4] - dq[1];
  g[1] -= in.kt * dtw;
  g[4] += in.kt * dtw;
  g[2] += in.ky[0] * dq[2] + in.ky[1] * dq[5];
  g[5] += in.ky[1] * dq[2] + in.ky[2] * dq[5];
  g[3] += in.kz[0] * dq[3] + in.kz[1] * dq[6];
  g[6] += in.kz[1] * dq[3] + in.kz[2] * dq[6];
  // Damping proportional to each block's stiffness: c = (2ζ/ω) K.
  const T* qd = p.qd;
  T* gd = out.gd;
  gd[0] = in.cd[0] * in.ka * qd[0];
  const T dtwr = qd[4] - qd[1];
  gd[1] = -in.cd[1] * in.kt * dtwr;
  gd[4] = in.cd[1] * in.kt * dtwr;
  gd[2] = in.cd[2] * (in.ky[0] * qd[2] + in.ky[1] * qd[5]);
  gd[5] = in.cd[2] * (in.ky[1] * qd[2] + in.ky[2] * qd[5]);
  gd[3] = in.cd[3] * (in.kz[0] * qd[3] + in.kz[1] * qd[6]);
  gd[6] = in.cd[3] * (in.kz[1] * qd[3] + in.kz[2] * qd[6]);
  // Energies: trapezoid on the generalised work.
  {
    T dW = 0.5 * (in.g0[0] + g[0]) * dq[0];
    T P = gd[0] * qd[0];
    for (int k = 1; k < 7; ++k) {
      dW += 0.5 * (in.g0[k] + g[k]) * dq[k];
      P += gd[k] * qd[k];
    }
    out.dW = dW;
    out.P = P;
  }
  // Node loads by virtual work (beam.h): the end moments through the
  // tangent of the log, J⁻ᵀ(θ) g, and the frame's spin about the chord
  // (the σ terms) so that their power is exactly g·q̇.
  const V3<T> th_i{p.q[1], p.q[2], p.q[3]}, th_j{p.q[4], p.q[5], p.q[6]};
  const V3<T> Mi = Mul(p.R_WE, TangentInv(th_i, p.beta_i,
                                          V3<T>{g[1] + gd[1], g[2] + gd[2], g[3] + gd[3]}, 0.5));
  const V3<T> Mj = Mul(p.R_WE, TangentInv(th_j, p.beta_j,
                                          V3<T>{g[4] + gd[4], g[5] + gd[5], g[6] + gd[6]}, 0.5));
  const V3<T> S = Mi + Mj;
  const T sigma = Dot(S, p.ex);
  const T inv_L = 1.0 / p.L;
  out.F_j = Scale(T(-(g[0] + gd[0])), p.ex) + Scale(inv_L, Cross(S, p.ex)) -
            Scale(sigma, p.chord_spin);
  out.M_b = Cross(p.r_j, out.F_j) - (Mj - Scale(sigma, p.spin_b));
  out.M_a = -Cross(p.r_i, out.F_j) - (Mi - Scale(sigma, p.spin_a));
}

}  // namespace openkrash::beam_kernel

#pragma GCC diagnostic pop
