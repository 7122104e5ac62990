// Initial balance: Newton on the static residual (balance.h).
#include "engine/balance.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <memory>

#include "engine/aero.h"
#include "engine/beam.h"
#include "engine/dynamics.h"
#include "engine/simulation.h"
#include "engine/state.h"

namespace openkrash {
namespace {

class StaticProblem {
 public:
  explicit StaticProblem(const Model& m) : m_(m), ws_(MakeWorkspace(m)) {
    for (int i = 0; i < m.nmass; ++i)
      if (m.mass_kind[i] == MassKind::kFree) free_.push_back(i);
    y_.Resize(m.nmass);
    f_.Resize(m.nmass);
    ResetHistories(m, base_);
    ResetHistories(m, next_);
    // Length scale of the rotation rows and unknowns: the model's size.
    Vec3 cg = Vec3::Zero();
    double mt = 0;
    for (int i : free_) cg += m.mass_m[i] * m.init_p[i], mt += m.mass_m[i];
    if (mt > 0) cg /= mt;
    double L = 0;
    for (int i : free_) L = std::max(L, (m.init_p[i] - cg).norm());
    for (int s = 0; s < m.nspring; ++s) L = std::max(L, m.spring_length[s]);
    L_ = L > 0 ? L : 1.0 / m.units.to_m;
    mass_ = mt;
    const Vec3 v0 = free_.empty() ? Vec3::Zero() : m.init_v[free_[0]];
    relieve_ = !m.aero.empty() && v0.norm() > 0;
    if (relieve_) path_ = v0.normalized();
  }

  int size() const { return 6 * static_cast<int>(free_.size()); }
  const std::vector<int>& free() const { return free_; }
  double length() const { return L_; }
  double path_deceleration() const { return a_path_; }
  Histories& committed() { return next_; }

  // Positions and attitudes for unknowns x (0: the initial ones).
  void Place(const Eigen::VectorXd& x) {
    for (int i = 0; i < m_.nmass; ++i) {
      y_.p_W[i] = m_.init_p[i];
      y_.q_WB[i] = m_.init_q[i];
      y_.v_W[i].setZero();
      y_.w_B[i].setZero();
    }
    for (size_t j = 0; j < free_.size(); ++j) {
      const int i = free_[j];
      y_.p_W[i] = m_.init_p[i] + x.segment<3>(6 * j);
      y_.q_WB[i] = (QuatExp(x.segment<3>(6 * j + 3)) * m_.init_q[i]).normalized();
    }
    ApplyKinematicMasses(m_, 0.0, y_);
  }

  // Scaled residual (g) at unknowns x; also leaves the evaluation's
  // committed histories in committed().
  Eigen::VectorXd Residual(const Eigen::VectorXd& x) {
    Place(x);
    ComputeAccelerations(m_, 0.0, y_, base_, 0.0, next_, f_, ws_);
    const int n = static_cast<int>(free_.size());
    std::vector<Vec3> F(n), M(n);
    for (int j = 0; j < n; ++j) {
      const int i = free_[j];
      const Mat3 R = ws_.R(i);
      F[j] = m_.mass_m[i] * f_.a_W[i];
      M[j] = R * (m_.mass_I[i] * f_.dw_B[i]);
    }
    // Aerodynamics at the flight condition (the evaluation above saw the
    // structure at rest).
    for (const AeroSurface& a : m_.aero) {
      const int r = a.ref_mass;
      const AeroLoad L = SurfaceLoad(a, ws_.R(r), m_.init_v[r], m_.init_w_B[r]);
      for (size_t k = 0; k < a.mass.size(); ++k)
        for (int j = 0; j < n; ++j)
          if (free_[j] == a.mass[k]) F[j] += a.fraction[k] * L.force_W, M[j] += a.fraction[k] * L.moment_W;
    }
    a_path_ = 0;
    if (relieve_ && mass_ > 0) {
      for (int j = 0; j < n; ++j) a_path_ += F[j].dot(path_);
      a_path_ /= mass_;
      for (int j = 0; j < n; ++j) F[j] -= m_.mass_m[free_[j]] * a_path_ * path_;
    }
    Eigen::VectorXd r(6 * n);
    const double g = m_.g_unit;
    for (int j = 0; j < n; ++j) {
      const double w = 1.0 / (m_.mass_m[free_[j]] * g);
      r.segment<3>(6 * j) = w * F[j];
      r.segment<3>(6 * j + 3) = (w / L_) * M[j];
    }
    return r;
  }

  // Per free mass: translational residual |F| / (m g), and the rotational
  // one as the tip acceleration |I⁻¹ M| L / g.
  void PerMass(const Eigen::VectorXd& x, std::vector<double>* tr, std::vector<double>* rot) {
    const Eigen::VectorXd r = Residual(x);
    tr->assign(m_.nmass, 0.0);
    rot->assign(m_.nmass, 0.0);
    for (size_t j = 0; j < free_.size(); ++j) {
      const int i = free_[j];
      (*tr)[i] = r.segment<3>(6 * j).norm();
      const Vec3 M = r.segment<3>(6 * j + 3) * (m_.mass_m[i] * m_.g_unit * L_);
      const Mat3 R = y_.q_WB[i].toRotationMatrix();
      const Vec3 dw = R * (m_.mass_I[i].inverse() * (R.transpose() * M));
      (*rot)[i] = dw.norm() * L_ / m_.g_unit;
    }
  }

 private:
  const Model& m_;
  Workspace ws_;
  BodyStates y_;
  BodyRates f_;
  Histories base_, next_;
  std::vector<int> free_;
  double L_ = 1, mass_ = 0, a_path_ = 0;
  bool relieve_ = false;
  Vec3 path_ = Vec3::Zero();
};

double MaxAbs(const Eigen::VectorXd& r) { return r.size() ? r.cwiseAbs().maxCoeff() : 0.0; }

}  // namespace

BalanceReport SolveInitialBalance(Model& m) {
  BalanceReport rep;
  StaticProblem prob(m);
  const int n = prob.size();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd r = prob.Residual(x);
  const double L = prob.length();
  // Unknowns scaled like the rows: translations by L, rotations as they are.
  Eigen::VectorXd scale(n);
  for (int k = 0; k < n; ++k) scale[k] = (k % 6) < 3 ? L : 1.0;
  const double h = 1e-7;  // forward-difference step (scaled unknowns)
  for (int it = 0; it < 60 && MaxAbs(r) > 1e-12; ++it) {
    Eigen::MatrixXd J(n, n);
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd xk = x;
      xk[k] += h * scale[k];
      J.col(k) = (prob.Residual(xk) - r) / h;
    }
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
    cod.setThreshold(1e-10);
    cod.compute(J);
    const Eigen::VectorXd dx = -cod.solve(r);
    // Backtracking: accept the first fraction of the step that lowers the
    // largest residual.
    const double r0 = MaxAbs(r);
    bool moved = false;
    for (double t = 1.0; t > 1e-6; t *= 0.5) {
      const Eigen::VectorXd xt = x + t * dx.cwiseProduct(scale);
      const Eigen::VectorXd rt = prob.Residual(xt);
      if (MaxAbs(rt) < r0) {
        x = xt;
        r = rt;
        moved = true;
        break;
      }
    }
    rep.iterations = it + 1;
    if (!moved) break;
  }
  prob.PerMass(x, &rep.residual_g, &rep.residual_rot_g);
  rep.path_deceleration = prob.path_deceleration();
  double worst = 0;
  int worst_mass = -1;
  for (int i = 0; i < m.nmass; ++i) {
    const double v = std::max(rep.residual_g[i], rep.residual_rot_g[i]);
    if (v > worst) worst = v, worst_mass = i;
  }
  rep.ok = worst <= kBalanceTolerance_g;
  if (!rep.ok) {
    bool touching = false;
    for (const SpringState& s : prob.committed().springs) touching |= s.in_contact;
    bool lifted = !m.aero.empty();
    for (int i = 0; i < m.nmass; ++i) lifted |= m.mass_lift_W[i] != Vec3::Zero();
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", worst);
    rep.message = "no static equilibrium found: after " + std::to_string(rep.iterations) +
                  " Newton steps mass \"" + m.mass_id[worst_mass] + "\" is left with a residual " +
                  "acceleration of " + buf + " g";
    if (!touching && !lifted)
      rep.message += " (nothing holds the model up: no spring touches the ground and no lift "
                     "carries it; start resting on the springs with initial.height 0)";
    return rep;
  }
  // The equilibrium, and the preloads of its committed evaluation.
  prob.Residual(x);
  for (size_t j = 0; j < prob.free().size(); ++j) {
    const int i = prob.free()[j];
    m.init_p[i] += x.segment<3>(6 * j);
    m.init_q[i] = (QuatExp(x.segment<3>(6 * j + 3)) * m.init_q[i]).normalized();
  }
  m.init_histories = std::make_shared<const Histories>(prob.committed());
  return rep;
}

}  // namespace openkrash
