// Initial balance: Newton on the static residual (balance.h).
#include "engine/balance.h"

#include <Eigen/Dense>
#include <algorithm>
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
    // The aerodynamic loads at the initial attitudes and velocities. They
    // are held while the masses move: loads that followed the attitudes
    // would couple yaw into side force through the drag, a direction
    // nothing else resists, and Newton would not settle.
    Colour();
    aero_F_.assign(free_.size(), Vec3::Zero());
    aero_M_.assign(free_.size(), Vec3::Zero());
    for (const AeroSurface& a : m.aero) {
      const int r = a.ref_mass;
      const AeroLoad L = SurfaceLoad(a, m.init_q[r].toRotationMatrix(), m.init_v[r], m.init_w_B[r]);
      for (size_t k = 0; k < a.mass.size(); ++k)
        for (size_t j = 0; j < free_.size(); ++j)
          if (free_[j] == a.mass[k]) aero_F_[j] += a.fraction[k] * L.force_W, aero_M_[j] += a.fraction[k] * L.moment_W;
    }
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
  Eigen::VectorXd Residual(const Eigen::VectorXd& x, bool relieve = true) {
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
    // Aerodynamics of the flight condition as given (the evaluation above
    // saw the structure at rest), held fixed.
    for (int j = 0; j < n; ++j) F[j] += aero_F_[j], M[j] += aero_M_[j];
    a_path_ = 0;
    if (relieve && relieve_ && mass_ > 0) {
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

  // The Jacobian of Residual at x by central differences with step h on
  // the scaled unknowns (scale). A mass's loads depend only on the masses
  // its beams join (the aerodynamic loads are held), so masses whose
  // neighbourhoods do not overlap are moved together: one pair of
  // evaluations per colour and degree of freedom instead of per unknown.
  // The relief along the flight path, which couples every mass, is
  // applied to the columns afterwards (it is linear in the residual).
  Eigen::MatrixXd Jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& scale, double h) {
    const int n = size();
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
    for (int c = 0; c < ncolors_; ++c) {
      for (int d = 0; d < 6; ++d) {
        Eigen::VectorXd xp = x, xm = x;
        for (size_t j = 0; j < free_.size(); ++j) {
          if (color_[j] != c) continue;
          xp[6 * j + d] += h * scale[6 * j + d];
          xm[6 * j + d] -= h * scale[6 * j + d];
        }
        const Eigen::VectorXd dr = (Residual(xp, false) - Residual(xm, false)) / (2 * h);
        for (size_t j = 0; j < free_.size(); ++j) {
          if (color_[j] != c) continue;
          for (int k : near_[j]) J.block<6, 1>(6 * k, 6 * j + d) = dr.segment<6>(6 * k);
        }
      }
    }
    if (relieve_ && mass_ > 0) {
      // r_i -= path Σ_k (m_k / M) path·r_k on the translation rows.
      for (int col = 0; col < n; ++col) {
        double t = 0;
        for (size_t k = 0; k < free_.size(); ++k)
          t += m_.mass_m[free_[k]] / mass_ * path_.dot(J.block<3, 1>(6 * k, col));
        for (size_t k = 0; k < free_.size(); ++k) J.block<3, 1>(6 * k, col) -= t * path_;
      }
    }
    return J;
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
  // near_[j]: the free masses whose loads mass j's motion changes (itself
  // and those its beams join); colour_: a distance-2 colouring, so no two
  // masses of one colour change the loads of a common mass.
  void Colour() {
    const int n = static_cast<int>(free_.size());
    std::vector<int> slot(m_.nmass, -1);
    for (int j = 0; j < n; ++j) slot[free_[j]] = j;
    near_.assign(n, {});
    for (int j = 0; j < n; ++j) near_[j].push_back(j);
    for (int b = 0; b < m_.nbeam; ++b) {
      const int a = slot[m_.beam_mass_i[b]], c = slot[m_.beam_mass_j[b]];
      if (a < 0 || c < 0) continue;
      if (std::find(near_[a].begin(), near_[a].end(), c) == near_[a].end()) near_[a].push_back(c);
      if (std::find(near_[c].begin(), near_[c].end(), a) == near_[c].end()) near_[c].push_back(a);
    }
    color_.assign(n, -1);
    ncolors_ = 0;
    std::vector<int> used;
    for (int j = 0; j < n; ++j) {
      used.clear();
      for (int k : near_[j])
        for (int l : near_[k])
          if (color_[l] >= 0) used.push_back(color_[l]);
      int c = 0;
      while (std::find(used.begin(), used.end(), c) != used.end()) ++c;
      color_[j] = c;
      ncolors_ = std::max(ncolors_, c + 1);
    }
  }

  const Model& m_;
  Workspace ws_;
  BodyStates y_;
  BodyRates f_;
  Histories base_, next_;
  std::vector<int> free_;
  std::vector<std::vector<int>> near_;
  std::vector<int> color_;
  int ncolors_ = 0;
  std::vector<Vec3> aero_F_, aero_M_;  // per free mass, ground axes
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
  const double L = prob.length();
  // Unknowns scaled like the rows: translations by L, rotations as they are.
  Eigen::VectorXd scale(n);
  for (int k = 0; k < n; ++k) scale[k] = (k % 6) < 3 ? L : 1.0;
  const double h = 1e-6;  // difference step (scaled unknowns)
  // The load at rest in the initial position: internal loads are zero
  // there, so r(x) - (1 - λ) r(0) is the problem with the external loads
  // scaled by λ, for continuation.
  const Eigen::VectorXd r_zero = prob.Residual(Eigen::VectorXd::Zero(n));
  // Newton at load factor λ from x; true when the largest residual is
  // down to `accept` (g) and no step lowers it further.
  auto newton = [&](Eigen::VectorXd& x, double lambda, double accept, int max_it) {
    Eigen::VectorXd r = prob.Residual(x) - (1 - lambda) * r_zero;
    for (int it = 0; it < max_it && MaxAbs(r) > 1e-12; ++it) {
      // Central differences: a direction the loads depend on only to
      // second order must come out null, not h times its curvature.
      const Eigen::MatrixXd J = prob.Jacobian(x, scale, h);
      Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
      cod.setThreshold(1e-8);
      cod.compute(J);
      const Eigen::VectorXd dx = -cod.solve(r);
      // Backtracking (Armijo on |r|², what the least-squares step lowers).
      const double r0 = r.squaredNorm();
      bool moved = false;
      for (double t = 1.0; t > 1e-4; t *= 0.5) {
        const Eigen::VectorXd xt = x + t * dx.cwiseProduct(scale);
        const Eigen::VectorXd rt = prob.Residual(xt) - (1 - lambda) * r_zero;
        if (rt.squaredNorm() <= (1 - 1e-4 * t) * r0) {
          x = xt;
          r = rt;
          moved = true;
          break;
        }
      }
      ++rep.iterations;
      if (!moved) break;
    }
    return MaxAbs(r) <= accept;
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  if (!newton(x, 1.0, kBalanceTolerance_g, 40)) {
    // Too far from the start for Newton (a flexible structure, large
    // deflections): load the structure in steps, halving a step that fails.
    x.setZero();
    double lambda = 0, step = 0.125;
    while (lambda < 1 && step > 1e-3) {
      const double target = std::min(1.0, lambda + step);
      Eigen::VectorXd xt = x;
      if (newton(xt, target, target < 1 ? 1e-8 : kBalanceTolerance_g, 30)) {
        x = xt;
        lambda = target;
        step = std::min(0.25, 2 * step);
      } else {
        step *= 0.5;
      }
    }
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
