#include "engine/integrator.h"

#include <utility>

#include "engine/dynamics.h"
#include "engine/lane_vec.h"
#include "engine/mass_lanes.h"
#include "engine/lanes.h"

// Lanes of D4 live only inside always_inline code (lanes.h).
#pragma GCC diagnostic ignored "-Wpsabi"

namespace openkrash {
namespace {

// After an evaluation into ws.h_trial and `rates`, make it the committed
// history and accumulate the external work by the trapezoid.
void Commit(State& s, Workspace& ws, double h) {
  std::swap(s.h, ws.h_trial);
  s.work_external += 0.5 * (s.external_power + ws.external_power) * h;
  s.external_power = ws.external_power;
}

using lanes::At;
using lanes::Bc;

// --- the KRASH predictor and corrector over lanes of masses ---------------
// Masses [i, i + W) as one lane each (W = 4 for D4, 1 for double): the
// per-mass arithmetic is the same either way (lanes.h), so the tail and a
// CPU without AVX2 give the numbers a batch would.

using lanes::LoadQ;
using lanes::LoadQdot;
using lanes::LoadV;
using lanes::StoreQ;
using lanes::StoreQdot;
using lanes::StoreV;

template <class T>
OPENKRASH_LANE_INLINE lanes::V3<T> Axpy(const lanes::V3<T>& y, const T& a, const lanes::V3<T>& x) {
  return y + lanes::Scale(a, x);
}
// q̇ = ½ q ⊗ (0, w_B).
template <class T>
OPENKRASH_LANE_INLINE lanes::Q4<T> QDot(const lanes::Q4<T>& q, const lanes::V3<T>& w) {
  const lanes::Q4<T> r = lanes::Mul(q, lanes::Q4<T>{Bc<T>(0.0), w.x, w.y, w.z});
  return {0.5 * r.w, 0.5 * r.x, 0.5 * r.y, 0.5 * r.z};
}

// u_p = u(t - Δt) + 2Δt u̇(t) for masses [i, i + W).
template <class T, bool kT>
OPENKRASH_LANE_INLINE void Predict(int i, double h, const State& s, Workspace& ws) {
  const T h2 = Bc<T>(2 * h);
  BodyStates& yp = ws.y_trial;
  const lanes::Q4<T> qd = QDot(LoadQ<T, kT>(s.y.q_WB, i), LoadV<T, kT>(s.y.w_B, i));
  StoreQdot<kT>(ws.qdot, i, qd);  // the corrector's u̇(t) for the attitude
  StoreV<kT>(yp.p_W, i, Axpy(LoadV<T, kT>(s.y_prev.p_W, i), h2, LoadV<T, kT>(s.y.v_W, i)));
  StoreV<kT>(yp.v_W, i, Axpy(LoadV<T, kT>(s.y_prev.v_W, i), h2, LoadV<T, kT>(s.f.a_W, i)));
  StoreV<kT>(yp.w_B, i, Axpy(LoadV<T, kT>(s.y_prev.w_B, i), h2, LoadV<T, kT>(s.f.dw_B, i)));
  const lanes::Q4<T> q0 = LoadQ<T, kT>(s.y_prev.q_WB, i);
  StoreQ<kT>(yp.q_WB, i,
         Normalized(lanes::Q4<T>{q0.w + h2 * qd.w, q0.x + h2 * qd.x, q0.y + h2 * qd.y,
                              q0.z + h2 * qd.z}));
}

// u_c = u(t) + Δt/2 (u̇(t+Δt) + u̇(t)); u(t+Δt) = 0.8 u_c + 0.2 u_p, into
// s.y_prev (u(t - Δt) is no longer needed).
template <class T, bool kT>
OPENKRASH_LANE_INLINE void Correct(int i, double h, State& s, const Workspace& ws) {
  const T hh = Bc<T>(0.5 * h);
  const BodyStates& yp = ws.y_trial;
  BodyStates& yn = s.y_prev;
  auto blend = [](const lanes::V3<T>& c, const lanes::V3<T>& p) {
    return lanes::Scale(Bc<T>(0.8), c) + lanes::Scale(Bc<T>(0.2), p);
  };
  const lanes::V3<T> v = LoadV<T, kT>(s.y.v_W, i);
  const lanes::V3<T> pc = Axpy(LoadV<T, kT>(s.y.p_W, i), hh, LoadV<T, kT>(yp.v_W, i) + v);
  const lanes::V3<T> vc = Axpy(v, hh, LoadV<T, kT>(ws.f_trial.a_W, i) + LoadV<T, kT>(s.f.a_W, i));
  const lanes::V3<T> wc =
      Axpy(LoadV<T, kT>(s.y.w_B, i), hh, LoadV<T, kT>(ws.f_trial.dw_B, i) + LoadV<T, kT>(s.f.dw_B, i));
  const lanes::Q4<T> qp = LoadQ<T, kT>(yp.q_WB, i);
  const lanes::Q4<T> dp = QDot(qp, LoadV<T, kT>(yp.w_B, i));
  const lanes::Q4<T> d0 = LoadQdot<T, kT>(ws.qdot, i);
  const lanes::Q4<T> q = LoadQ<T, kT>(s.y.q_WB, i);
  const lanes::Q4<T> qc{q.w + hh * (dp.w + d0.w), q.x + hh * (dp.x + d0.x), q.y + hh * (dp.y + d0.y),
                     q.z + hh * (dp.z + d0.z)};
  StoreV<kT>(yn.p_W, i, blend(pc, LoadV<T, kT>(yp.p_W, i)));
  StoreV<kT>(yn.v_W, i, blend(vc, LoadV<T, kT>(yp.v_W, i)));
  StoreV<kT>(yn.w_B, i, blend(wc, LoadV<T, kT>(yp.w_B, i)));
  StoreQ<kT>(yn.q_WB, i,
         Normalized(lanes::Q4<T>{0.8 * qc.w + 0.2 * qp.w, 0.8 * qc.x + 0.2 * qp.x,
                              0.8 * qc.y + 0.2 * qp.y, 0.8 * qc.z + 0.2 * qp.z}));
}

template <bool kPredict, bool kT>
OPENKRASH_LANE_INLINE void KrashPass(const Model& m, State& s, Workspace& ws) {
  const int n = m.nmass;
  int i = 0;
  for (; i + lanes::kWidth <= n; i += lanes::kWidth) {
    if constexpr (kPredict) Predict<lanes::D4, kT>(i, m.dt, s, ws);
    else Correct<lanes::D4, kT>(i, m.dt, s, ws);
  }
  for (; i < n; ++i) {
    if constexpr (kPredict) Predict<double, kT>(i, m.dt, s, ws);
    else Correct<double, kT>(i, m.dt, s, ws);
  }
}

__attribute__((target("avx512f,avx512vl"))) void PredictAvx512(const Model& m, State& s,
                                                                Workspace& ws) {
  KrashPass<true, true>(m, s, ws);
}
__attribute__((target("avx512f,avx512vl"))) void CorrectAvx512(const Model& m, State& s,
                                                                Workspace& ws) {
  KrashPass<false, true>(m, s, ws);
}
__attribute__((target("avx2"))) void PredictAvx2(const Model& m, State& s, Workspace& ws) {
  KrashPass<true, false>(m, s, ws);
}
__attribute__((target("avx2"))) void CorrectAvx2(const Model& m, State& s, Workspace& ws) {
  KrashPass<false, false>(m, s, ws);
}
void PredictSse2(const Model& m, State& s, Workspace& ws) { KrashPass<true, false>(m, s, ws); }
void CorrectSse2(const Model& m, State& s, Workspace& ws) { KrashPass<false, false>(m, s, ws); }

}  // namespace

void InitializeRates(const Model& m, State& s, Workspace& ws) {
  ApplyKinematicMasses(m, s.t, s.y);
  ComputeAccelerations(m, s.t, s.y, s.h, 0.0, ws.h_trial, s.f, ws);
  std::swap(s.h, ws.h_trial);
  s.external_power = ws.external_power;
}

void StepKrash(const Model& m, State& s, Workspace& ws) {
  const double h = m.dt;
  const int n = m.nmass;
  BodyStates& yp = ws.y_trial;

  // Self-start: without u(t-Δt), step back by Taylor series,
  //   p(t-Δt) = p - Δt v + Δt²/2 a,   v(t-Δt) = v - Δt a + Δt²/2 ȧ,
  // (likewise attitude and body rates) with the jerk ȧ from one trial
  // evaluation at the Euler point. A plain Euler predictor instead leaves
  // an O(Δt²) offset in the amplitude for the rest of the run (+0.17 % of
  // the energy at ω·Δt = 0.1); with this start the oscillator energy after
  // 16 periods is the characteristic root's 0.9835 at ω·Δt = 0.1 and
  // 0.99998 at 0.01 (docs/method.md, "Time integration"), whatever the
  // initial phase.
  if (!s.has_prev) {
    for (int i = 0; i < n; ++i) {
      yp.p_W[i] = s.y.p_W[i] + h * s.y.v_W[i];
      yp.v_W[i] = s.y.v_W[i] + h * s.f.a_W[i];
      yp.q_WB[i] = s.y.q_WB[i] * QuatExp(h * s.y.w_B[i]);
      yp.w_B[i] = s.y.w_B[i] + h * s.f.dw_B[i];
    }
    ApplyKinematicMasses(m, s.t + h, yp);
    ComputeAccelerations(m, s.t + h, yp, s.h, h, ws.h_trial, ws.f_trial, ws, Evaluation::kTrial);
    for (int i = 0; i < n; ++i) {
      const Vec3 jerk = ws.f_trial.a_W[i] - s.f.a_W[i];        // ȧ Δt
      const Vec3 djerk = ws.f_trial.dw_B[i] - s.f.dw_B[i];
      s.y_prev.p_W[i] = s.y.p_W[i] - h * s.y.v_W[i] + 0.5 * h * h * s.f.a_W[i];
      s.y_prev.v_W[i] = s.y.v_W[i] - h * s.f.a_W[i] + 0.5 * h * jerk;
      s.y_prev.q_WB[i] = s.y.q_WB[i] * QuatExp(-h * s.y.w_B[i] + 0.5 * h * h * s.f.dw_B[i]);
      s.y_prev.w_B[i] = s.y.w_B[i] - h * s.f.dw_B[i] + 0.5 * h * djerk;
    }
  }

  // Predictor.
  const bool avx512 = lanes::CpuHasAvx512vl(), avx2 = lanes::CpuHasAvx2();
  if (avx512) PredictAvx512(m, s, ws);
  else if (avx2) PredictAvx2(m, s, ws);
  else PredictSse2(m, s, ws);
  ApplyKinematicMasses(m, s.t + h, yp);
  ComputeAccelerations(m, s.t + h, yp, s.h, h, ws.h_trial, ws.f_trial, ws, Evaluation::kTrial);

  // Corrector and blend, written over y(t-Δt), which is no longer needed.
  BodyStates& yn = s.y_prev;
  if (avx512) CorrectAvx512(m, s, ws);
  else if (avx2) CorrectAvx2(m, s, ws);
  else CorrectSse2(m, s, ws);
  ApplyKinematicMasses(m, s.t + h, yn);
  std::swap(s.y, s.y_prev);  // y = y(t+Δt), y_prev = y(t)
  s.has_prev = true;

  // Committed evaluation at the new state.
  ComputeAccelerations(m, s.t + h, s.y, s.h, h, ws.h_trial, ws.f_trial, ws);
  std::swap(s.f, ws.f_trial);
  Commit(s, ws, h);
  s.t = static_cast<double>(s.step + 1) * h;
  ++s.step;
}

void StepVerlet(const Model& m, State& s, Workspace& ws) {
  const double h = m.dt;
  const int n = m.nmass;
  BodyStates& y1 = ws.y_trial;
  for (int i = 0; i < n; ++i) {
    const Vec3 v_half = s.y.v_W[i] + 0.5 * h * s.f.a_W[i];
    const Vec3 w_half = s.y.w_B[i] + 0.5 * h * s.f.dw_B[i];
    y1.p_W[i] = s.y.p_W[i] + h * v_half;
    y1.q_WB[i] = s.y.q_WB[i] * QuatExp(h * w_half);
    y1.q_WB[i].normalize();
    // Extrapolated velocities for damping and gyroscopic terms.
    y1.v_W[i] = s.y.v_W[i] + h * s.f.a_W[i];
    y1.w_B[i] = s.y.w_B[i] + h * s.f.dw_B[i];
  }
  ApplyKinematicMasses(m, s.t + h, y1);
  ComputeAccelerations(m, s.t + h, y1, s.h, h, ws.h_trial, ws.f_trial, ws);
  for (int i = 0; i < n; ++i) {
    if (m.mass_kind[i] != MassKind::kFree) continue;
    y1.v_W[i] = s.y.v_W[i] + 0.5 * h * (s.f.a_W[i] + ws.f_trial.a_W[i]);
    y1.w_B[i] = s.y.w_B[i] + 0.5 * h * (s.f.dw_B[i] + ws.f_trial.dw_B[i]);
  }
  std::swap(s.y_prev, s.y);
  std::swap(s.y, ws.y_trial);
  s.has_prev = true;
  std::swap(s.f, ws.f_trial);
  Commit(s, ws, h);
  s.t = static_cast<double>(s.step + 1) * h;
  ++s.step;
}

}  // namespace openkrash
