// Stable time-step estimate (docs/method.md, "Time integration").
//
// Each element's stiffness is linearised at t = 0 onto the six velocities
// (v_W, w_W) of the masses it joins, K_e = Bᵀ K_q B, with B the map from
// mass velocities to generalised rates used by beam.cc. The highest natural
// frequency of the assembled structure is bounded by Gershgorin's theorem on
// M⁻¹K: ω²_max ≤ max over rows of Σ|K_row| / M_row (rotational rows use the
// smallest principal moment). The krash scheme is stable to ω·Δt = 1.5,
// Verlet to 2. The element with the largest own bound is named stiffest.
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "engine/stable_dt.h"

#include "engine/beam.h"
#include "engine/ground.h"

namespace openkrash {
namespace {

Mat3 Skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace

void EstimateStableStep(Model& m) {
  const int n = m.nmass;
  std::vector<double> rowsum(6 * n, 0.0);
  std::vector<double> row_mass(6 * n, 0.0);
  for (int i = 0; i < n; ++i) {
    Eigen::SelfAdjointEigenSolver<Mat3> es(m.mass_I[i]);
    const double imin = es.eigenvalues().minCoeff();
    for (int k = 0; k < 3; ++k) row_mass[6 * i + k] = m.mass_m[i];
    for (int k = 3; k < 6; ++k) row_mass[6 * i + k] = imin;
  }
  double best = 0;
  std::string best_name = "no element";

  auto add_element = [&](const Eigen::MatrixXd& K, const std::vector<int>& masses,
                         const std::string& name) {
    double own = 0;
    for (size_t a = 0; a < masses.size(); ++a) {
      const int mi = masses[a];
      if (m.mass_kind[mi] != MassKind::kFree) continue;
      for (int k = 0; k < 6; ++k) {
        const int r = static_cast<int>(6 * a) + k;
        double s = 0;
        for (size_t b = 0; b < masses.size(); ++b) {
          if (m.mass_kind[masses[b]] != MassKind::kFree) continue;
          for (int c = 0; c < 6; ++c) s += std::abs(K(r, 6 * b + c));
        }
        rowsum[6 * mi + k] += s;
        if (row_mass[6 * mi + k] > 0) own = std::max(own, s / row_mass[6 * mi + k]);
      }
    }
    if (own > best) {
      best = own;
      best_name = name;
    }
  };

  for (int b = 0; b < m.nbeam; ++b) {
    const int ma = m.beam_mass_i[b], mb = m.beam_mass_j[b];
    const BeamConstants bc = GetBeamConstants(m, b);
    const Vec3 r_i = m.init_q[ma] * bc.r_i;
    const Vec3 r_j = m.init_q[mb] * bc.r_j;
    const Vec3 chord = (m.init_p[mb] + r_j) - (m.init_p[ma] + r_i);
    const double L = chord.norm();
    const Vec3 ex = chord / L;
    const Mat3 R_WE = (m.init_q[ma] * bc.q_iE0).toRotationMatrix();
    // v_rel = V * u with u = (v_A, w_A, v_B, w_B).
    Eigen::Matrix<double, 3, 12> V;
    V << -Mat3::Identity(), Skew(r_i), Mat3::Identity(), -Skew(r_j);
    Eigen::Matrix<double, 3, 12> WA = Eigen::Matrix<double, 3, 12>::Zero();
    Eigen::Matrix<double, 3, 12> WB = Eigen::Matrix<double, 3, 12>::Zero();
    WA.block<3, 3>(0, 3) = Mat3::Identity();
    WB.block<3, 3>(0, 9) = Mat3::Identity();
    const Eigen::Matrix<double, 3, 12> wE =
        Skew(ex) * V / L + 0.5 * ex * ex.transpose() * (WA + WB);
    Eigen::Matrix<double, 7, 12> B;
    B.row(0) = ex.transpose() * V;
    B.block<3, 12>(1, 0) = R_WE.transpose() * (WA - wE);
    B.block<3, 12>(4, 0) = R_WE.transpose() * (WB - wE);
    double K7[49];
    BeamStiffnessMatrix(m, b, K7);
    Eigen::Map<Eigen::Matrix<double, 7, 7, Eigen::RowMajor>> Kq(K7);
    const Eigen::MatrixXd K = B.transpose() * Kq * B;
    add_element(K, {ma, mb}, "beam \"" + m.beam_id[b] + "\"");
  }

  for (int s = 0; s < m.nspring; ++s) {
    // A ground spring acts on one mass through its tip point.
    const int mi = m.spring_mass[s];
    const Vec3 r = m.init_q[mi] * m.spring_r_B[s];
    const Vec3 d = SpringAxisAtStart(m, s);
    const double k = SpringStiffnessBound(m, s);
    Eigen::Matrix<double, 1, 6> J;
    J << d.transpose(), (r.cross(d)).transpose();
    Eigen::MatrixXd K = k * J.transpose() * J;
    // Friction stick spring acts in the ground plane: bound it the same way.
    const double kt = m.spring_k_stick[s];
    if (kt > 0) {
      for (const Vec3& t : {Vec3(m.ground_normal.z(), 0, -m.ground_normal.x()), Vec3(0, 1, 0)}) {
        Eigen::Matrix<double, 1, 6> Jt;
        Jt << t.transpose(), (r.cross(t)).transpose();
        K += kt * Jt.transpose() * Jt;
      }
    }
    add_element(K, {mi}, "spring \"" + m.spring_id[s] + "\"");
  }

  double w2 = 0;
  for (int r = 0; r < 6 * n; ++r)
    if (row_mass[r] > 0) w2 = std::max(w2, rowsum[r] / row_mass[r]);
  m.omega_max = std::sqrt(w2);
  const double limit = m.integrator == Integrator::kKrash ? 1.5 : 2.0;
  m.dt_stable = w2 > 0 ? limit / m.omega_max : std::numeric_limits<double>::infinity();
  m.stiffest = best_name;
}

}  // namespace openkrash
