#include "engine/curve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

namespace openkrash {
namespace {

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string PointPath(std::string_view base, size_t i, int component) {
  std::string p(base);
  p += '/';
  p += std::to_string(i);
  if (component >= 0) {
    p += '/';
    p += std::to_string(component);
  }
  return p;
}

[[noreturn]] void ThrowIssues(const char* what,
                              const std::vector<CurveIssue>& issues) {
  std::string msg = what;
  for (const auto& issue : issues) msg += "\n  " + issue.ToString();
  throw std::invalid_argument(msg);
}

}  // namespace

std::string CurveIssue::ToString() const {
  // "/points/3/0" -> "points[3][0]", "/params/Fy" -> "params.Fy".
  std::string out;
  size_t pos = 0;
  while (pos < where.size()) {
    size_t next = where.find('/', pos + 1);
    std::string seg =
        where.substr(pos + 1, next == std::string::npos ? next : next - pos - 1);
    bool numeric = !seg.empty() &&
                   std::all_of(seg.begin(), seg.end(),
                               [](char c) { return c >= '0' && c <= '9'; });
    if (numeric) {
      out += "[" + seg + "]";
    } else {
      if (!out.empty()) out += '.';
      out += seg;
    }
    pos = next == std::string::npos ? where.size() : next;
  }
  return out.empty() ? message : out + ": " + message;
}

// --- Validation -----------------------------------------------------------

// Loads, deflections and parameters are 0 or of a magnitude in
// [1e-50, 1e50]: beyond, the curve's own arithmetic overflows (areas F d,
// slopes dF / dd, the deflection where a slope reaches a load). The fuzzer
// found both ends (fuzz/README.md): loads of 6e229 integrated to
// inf - inf = NaN, a tension_only k of 2.4e-314 reached a load only at
// u = inf. With these bounds every slope is within 1e100, every load and
// area within 4x the curve's extent stays below 1e201. No unit system of a
// structure comes near them.
constexpr double kMinCurveMagnitude = 1e-50;
constexpr double kMaxCurveMagnitude = 1e50;
constexpr const char* kMagnitudeMessage =
    "must be 0 or of a magnitude within 1e-50 to 1e50 (the curve's arithmetic must stay finite)";

bool MagnitudeOk(double v) {
  const double a = std::fabs(v);
  return a == 0.0 || (a >= kMinCurveMagnitude && a <= kMaxCurveMagnitude);
}

std::vector<CurveIssue> ValidateCurvePoints(std::span<const CurvePoint> points,
                                            CurveKind kind,
                                            std::string_view base) {
  std::vector<CurveIssue> issues;
  const size_t n = points.size();
  if (n == 0) {
    issues.push_back({std::string(base), "must have at least one point"});
    return issues;
  }
  bool all_finite = true;
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(points[i].d)) {
      issues.push_back({PointPath(base, i, 0), "deflection must be finite"});
      all_finite = false;
    } else if (!MagnitudeOk(points[i].d)) {
      issues.push_back({PointPath(base, i, 0), kMagnitudeMessage});
      all_finite = false;
    }
    if (!std::isfinite(points[i].f)) {
      issues.push_back({PointPath(base, i, 1), kind == CurveKind::kKr
                                                   ? "KR must be finite"
                                                   : "load must be finite"});
      all_finite = false;
    } else if (!MagnitudeOk(points[i].f)) {
      issues.push_back({PointPath(base, i, 1), kMagnitudeMessage});
      all_finite = false;
    }
  }
  if (!all_finite) return issues;

  bool one_sided = true;
  for (const auto& p : points) one_sided = one_sided && p.d >= 0.0;

  for (size_t i = 0; i < n; ++i) {
    const CurvePoint& p = points[i];
    if (kind == CurveKind::kCrush) {
      if (p.d < 0.0) {
        issues.push_back({PointPath(base, i, 0),
                          "crush must be >= 0, got " + Num(p.d)});
      }
      if (i > 0 && p.d < points[i - 1].d) {
        issues.push_back({PointPath(base, i, 0),
                          "crush must not decrease, got " + Num(p.d) +
                              " after " + Num(points[i - 1].d)});
      }
      if (p.f < 0.0) {
        issues.push_back(
            {PointPath(base, i, 1), "load must be >= 0, got " + Num(p.f)});
      }
      continue;
    }
    if (i > 0 && !(p.d > points[i - 1].d)) {
      issues.push_back({PointPath(base, i, 0),
                        "deflection must increase, got " + Num(p.d) +
                            " after " + Num(points[i - 1].d)});
    }
    if (kind == CurveKind::kKr) {
      if (p.f < 0.0) {
        issues.push_back(
            {PointPath(base, i, 1), "KR must be >= 0, got " + Num(p.f)});
      }
      continue;
    }
    // Load-deflection: loads act with the deflection, so that the strain
    // energy ∫F dd of the backbone is never negative.
    if (p.f * p.d < 0.0) {
      issues.push_back({PointPath(base, i, 1),
                        "load must have the sign of the deflection, got " +
                            Num(p.f) + " at " + Num(p.d)});
    }
    if (one_sided && p.d == 0.0 && p.f != 0.0) {
      issues.push_back({PointPath(base, i, 1),
                        "a curve given for d >= 0 is mirrored and must pass "
                        "through (0, 0), got load " +
                            Num(p.f) + " at 0"});
    }
  }
  if (kind == CurveKind::kLoadDeflection && one_sided && n == 1 &&
      points[0].d == 0.0) {
    issues.push_back({PointPath(base, 0, 0),
                      "needs a point with deflection != 0"});
  }
  if (kind == CurveKind::kCrush && n < 2) {
    issues.push_back({std::string(base), "must have at least two points"});
  }
  return issues;
}

// --- Construction ---------------------------------------------------------

Curve Curve::Build(std::vector<double> d, std::vector<double> f, bool hold_low,
                   bool hold_high, bool mirrored) {
  // A falling end segment extrapolated with its slope would change the sign
  // of the load; stop it at zero instead (explicit point, then held).
  const size_t m = d.size();
  if (m >= 2 && !hold_high && d[m - 1] > d[m - 2]) {
    const double s = (f[m - 1] - f[m - 2]) / (d[m - 1] - d[m - 2]);
    if (f[m - 1] * s < 0.0) {
      d.push_back(d[m - 1] - f[m - 1] / s);
      f.push_back(0.0);
      hold_high = true;
    }
  }
  if (m >= 2 && !hold_low && d[1] > d[0]) {
    const double s = (f[1] - f[0]) / (d[1] - d[0]);
    if (f[0] * s > 0.0) {
      d.insert(d.begin(), d[0] - f[0] / s);
      f.insert(f.begin(), 0.0);
      hold_low = true;
    }
  }
  Curve c;
  c.d_ = std::move(d);
  c.f_ = std::move(f);
  c.hold_low_ = hold_low;
  c.hold_high_ = hold_high;
  c.mirrored_ = mirrored;
  const size_t n = c.d_.size();
  c.slope_.assign(n, 0.0);
  c.area_.assign(n, 0.0);
  for (size_t i = 0; i + 1 < n; ++i) {
    const double h = c.d_[i + 1] - c.d_[i];
    c.slope_[i] = h > 0.0 ? (c.f_[i + 1] - c.f_[i]) / h : 0.0;
    c.area_[i + 1] = c.area_[i] + 0.5 * (c.f_[i] + c.f_[i + 1]) * h;
  }
  return c;
}

Curve Curve::FromPoints(std::span<const CurvePoint> points,
                        Extrapolation extrapolation) {
  auto issues = ValidateCurvePoints(points, CurveKind::kLoadDeflection);
  if (!issues.empty()) ThrowIssues("invalid load-deflection curve", issues);
  bool one_sided = true;
  for (const auto& p : points) one_sided = one_sided && p.d >= 0.0;
  const bool hold = extrapolation == Extrapolation::kHoldLoad;
  std::vector<double> d, f;
  if (one_sided) {
    for (size_t i = points.size(); i-- > 0;) {
      if (points[i].d > 0.0) {
        d.push_back(-points[i].d);
        f.push_back(-points[i].f);
      }
    }
    d.push_back(0.0);
    f.push_back(0.0);
  }
  for (const auto& p : points) {
    if (one_sided && p.d == 0.0) continue;
    d.push_back(p.d);
    f.push_back(p.f);
  }
  return Build(std::move(d), std::move(f), hold, hold, one_sided);
}

Curve Curve::FromPointsAsGiven(std::span<const CurvePoint> points,
                               Extrapolation extrapolation) {
  // Crush rules are the weakest (non-decreasing d); loads may be of any sign
  // here only if the caller has checked them itself.
  std::vector<double> d, f;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].d) || !std::isfinite(points[i].f) ||
        (i > 0 && points[i].d < points[i - 1].d)) {
      throw std::invalid_argument("invalid curve: points[" + std::to_string(i) +
                                  "] not finite or deflection decreasing");
    }
    d.push_back(points[i].d);
    f.push_back(points[i].f);
  }
  if (d.empty()) throw std::invalid_argument("invalid curve: no points");
  const bool hold = extrapolation == Extrapolation::kHoldLoad;
  return Build(std::move(d), std::move(f), hold, hold, false);
}

Curve Curve::FromKrTable(std::span<const CurvePoint> kr_points, double k,
                         Extrapolation extrapolation) {
  auto issues = ValidateCurvePoints(kr_points, CurveKind::kKr);
  if (!(k > 0.0) || !std::isfinite(k)) {
    issues.push_back({"", "elastic stiffness for a KR table must be > 0, got " +
                              Num(k)});
  }
  if (!issues.empty()) ThrowIssues("invalid KR table", issues);
  const size_t n = kr_points.size();
  bool one_sided = true;
  for (const auto& p : kr_points) one_sided = one_sided && p.d >= 0.0;

  // KR(x): linear between points, constant beyond the ends.
  auto kr_at = [&](double x) {
    if (x <= kr_points[0].d) return kr_points[0].f;
    if (x >= kr_points[n - 1].d) return kr_points[n - 1].f;
    size_t i = 1;
    while (kr_points[i].d < x) ++i;
    const CurvePoint& a = kr_points[i - 1];
    const CurvePoint& b = kr_points[i];
    return a.f + (b.f - a.f) * (x - a.d) / (b.d - a.d);
  };
  // Nodes: table deflections plus 0, and (unless held) one tail interval of
  // constant KR at each end so the extrapolation slope is exactly k*KR_end.
  std::vector<double> x;
  for (const auto& p : kr_points) {
    if (!one_sided || p.d > 0.0) x.push_back(p.d);
  }
  x.push_back(0.0);
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  const bool hold = extrapolation == Extrapolation::kHoldLoad;
  if (!hold) {
    const double span = std::max(x.back() - x.front(), 1e-3);
    if (!one_sided) x.insert(x.begin(), x.front() - span);
    x.push_back(x.back() + span);
  }
  const size_t zero = static_cast<size_t>(
      std::find(x.begin(), x.end(), 0.0) - x.begin());

  // Integrate outward from 0; the trapezoid is exact for linear KR.
  auto integrate = [&](double xa, double xb, double fa,
                       std::vector<double>& xs, std::vector<double>& fs) {
    const double ka = kr_at(xa), kb = kr_at(xb);
    const int m = ka == kb ? 1 : kKrSubdivisions;
    double xp = xa, kp = ka, fp = fa;
    for (int j = 1; j <= m; ++j) {
      const double xj = j == m ? xb : xa + (xb - xa) * j / m;
      const double kj = kr_at(xj);
      fp += k * 0.5 * (kp + kj) * (xj - xp);
      xp = xj;
      kp = kj;
      xs.push_back(xj);
      fs.push_back(fp);
    }
  };
  std::vector<double> xr{0.0}, fr{0.0};
  for (size_t i = zero; i + 1 < x.size(); ++i) {
    integrate(x[i], x[i + 1], fr.back(), xr, fr);
  }
  std::vector<double> xl, fl;  // from 0 downward
  double f_low = 0.0;
  for (size_t i = zero; i > 0; --i) {
    std::vector<double> xs, fs;
    integrate(x[i], x[i - 1], f_low, xs, fs);
    xl.insert(xl.end(), xs.begin(), xs.end());
    fl.insert(fl.end(), fs.begin(), fs.end());
    f_low = fl.back();
  }
  std::vector<double> d, f;
  if (one_sided) {
    for (size_t i = xr.size(); i-- > 1;) {
      d.push_back(-xr[i]);
      f.push_back(-fr[i]);
    }
  } else {
    for (size_t i = xl.size(); i-- > 0;) {
      d.push_back(xl[i]);
      f.push_back(fl[i]);
    }
  }
  d.insert(d.end(), xr.begin(), xr.end());
  f.insert(f.end(), fr.begin(), fr.end());
  return Build(std::move(d), std::move(f), hold, hold, one_sided);
}

Curve Curve::FromPair(const Curve& tension, const Curve& compression) {
  const double f0_t = tension.Load(0.0);
  const double f0_c = compression.Load(0.0);
  const double scale =
      std::max({1.0, std::fabs(f0_t), std::fabs(f0_c)});
  if (std::fabs(f0_t - f0_c) > 1e-9 * scale) {
    throw std::invalid_argument(
        "tension and compression curves must give the same load at d = 0, got " +
        Num(f0_t) + " and " + Num(f0_c));
  }
  std::vector<double> d, f;
  bool any = false;
  for (int i = 0; i < compression.size(); ++i) {
    if (compression.d_[i] < 0.0) {
      d.push_back(compression.d_[i]);
      f.push_back(compression.f_[i]);
      any = true;
    }
  }
  if (!any) {
    d.push_back(-1.0);
    f.push_back(compression.Load(-1.0));
  }
  d.push_back(0.0);
  f.push_back(f0_t);
  any = false;
  for (int i = 0; i < tension.size(); ++i) {
    if (tension.d_[i] > 0.0) {
      d.push_back(tension.d_[i]);
      f.push_back(tension.f_[i]);
      any = true;
    }
  }
  if (!any) {
    d.push_back(1.0);
    f.push_back(tension.Load(1.0));
  }
  Curve c = Build(std::move(d), std::move(f), compression.hold_low_,
                  tension.hold_high_, false);
  c.nonlinear_elastic_ =
      tension.nonlinear_elastic_ && compression.nonlinear_elastic_;
  return c;
}

Curve Curve::Linear(double k) {
  const CurvePoint p[] = {{1.0, k}};
  return FromPoints(p);
}

// --- Evaluation -----------------------------------------------------------

double Curve::SlopeLow() const {
  return hold_low_ || d_.size() < 2 ? 0.0 : slope_[0];
}

double Curve::SlopeHigh() const {
  return hold_high_ || d_.size() < 2 ? 0.0 : slope_[d_.size() - 2];
}

double Curve::Load(double d) const {
  double slope;
  return LoadAndSlope(d, +1, &slope);
}

double Curve::Slope(double d, int direction) const {
  double slope;
  LoadAndSlope(d, direction, &slope);
  return slope;
}

double Curve::LoadAndSlope(double d, int direction, double* slope, int* hint) const {
  const size_t n = d_.size();
  if (n == 0) {
    *slope = 0.0;
    return 0.0;
  }
  // The load takes the last breakpoint with d_[i] <= d, upper_bound's
  // index less one (right-continuous at vertical steps), as does the slope
  // towards +d; the slope towards -d takes lower_bound's, which differs only
  // by the breakpoints equal to d, just before it. The hint h is upper_bound's index when d_[h-1] <= d
  // < d_[h] (the ends open): the breakpoints are sorted, so that index is
  // the only one with the property.
  auto ub = d_.end();
  const long h = hint ? *hint : -1;
  if (h >= 0 && h <= static_cast<long>(n) && (h == 0 || d_[h - 1] <= d) &&
      (h == static_cast<long>(n) || d < d_[h])) {
    ub = d_.begin() + h;
  } else {
    ub = std::upper_bound(d_.begin(), d_.end(), d);
  }
  if (hint) *hint = static_cast<int>(ub - d_.begin());
  auto it = ub;
  if (direction < 0)
    while (it != d_.begin() && *(it - 1) == d) --it;
  if (it == d_.begin()) {
    *slope = SlopeLow();
  } else {
    const size_t j = static_cast<size_t>(it - d_.begin()) - 1;
    *slope = j >= n - 1 ? SlopeHigh() : slope_[j];
  }
  if (ub == d_.begin()) return f_[0] + SlopeLow() * (d - d_[0]);
  const size_t i = static_cast<size_t>(ub - d_.begin()) - 1;
  if (i == n - 1) return f_[n - 1] + SlopeHigh() * (d - d_[n - 1]);
  return f_[i] + slope_[i] * (d - d_[i]);
}

double Curve::MaxSlopePositive() const {
  const size_t n = d_.size();
  if (n == 0) return 0.0;
  double best = d_[n - 1] >= 0.0 ? SlopeHigh() : Slope(0.0, +1);
  for (size_t i = 0; i + 1 < n; ++i) {
    if (d_[i + 1] > 0.0 && d_[i + 1] > d_[i]) best = std::max(best, slope_[i]);
  }
  if (d_[0] > 0.0) best = std::max(best, SlopeLow());
  return best;
}

double Curve::Integral(double d) const {
  const size_t n = d_.size();
  if (n == 0) return 0.0;
  // A(x) = ∫_{d_0}^x F; every piece is linear, so the trapezoid is exact.
  auto area = [&](double x) {
    const auto it = std::upper_bound(d_.begin(), d_.end(), x);
    if (it == d_.begin()) return -0.5 * (Load(x) + f_[0]) * (d_[0] - x);
    const size_t i = static_cast<size_t>(it - d_.begin()) - 1;
    return area_[i] + 0.5 * (f_[i] + Load(x)) * (x - d_[i]);
  };
  return area(d) - area(0.0);
}

Curve::Reach Curve::FirstReach(double u_from, double target, int side) const {
  const double sg = side >= 0 ? 1.0 : -1.0;
  double cu = u_from;
  double cg = sg * Load(u_from);
  if (cg >= target) return {u_from, Load(u_from), true};
  double best_u = cu, best_g = cg;
  const int n = size();
  // Walk breakpoints beyond u_from in the direction of `side`.
  auto visit = [&](double xi, double gi) -> bool {
    if (gi >= target) {
      best_u = xi == cu ? xi : cu + (target - cg) * (xi - cu) / (gi - cg);
      return true;
    }
    if (gi > best_g) {
      best_g = gi;
      best_u = xi;
    }
    cu = xi;
    cg = gi;
    return false;
  };
  if (sg > 0) {
    for (int i = 0; i < n; ++i) {
      if (d_[i] <= u_from) continue;
      if (visit(d_[i], f_[i])) return {best_u, Load(best_u), true};
    }
    const double s = SlopeHigh();
    if (s > 0.0) {
      const double u = cu + (target - cg) / s;
      return {u, Load(u), true};
    }
  } else {
    for (int i = n - 1; i >= 0; --i) {
      if (d_[i] >= u_from) continue;
      // Leaving a vertical step downward starts from its lower value.
      if (visit(d_[i], -f_[i])) return {best_u, Load(best_u), true};
    }
    const double s = SlopeLow();
    if (s > 0.0) {
      const double u = cu - (target - cg) / s;
      return {u, Load(u), true};
    }
  }
  return {best_u, Load(best_u), false};
}

// --- Standard curves ------------------------------------------------------

Curve ElasticPlasticCurve(double k, double fy) {
  const double dy = fy / k;
  const CurvePoint p[] = {{dy, fy}, {2.0 * dy, fy}};
  return Curve::FromPoints(p);
}

Curve BilinearCurve(double k, double fy, double k2) {
  const double dy = fy / k;
  const CurvePoint p[] = {{dy, fy}, {2.0 * dy, fy + k2 * dy}};
  return Curve::FromPoints(p);
}

Curve SofteningCurve(double k, double fy, double d_soft, double f_res) {
  const double dy = fy / k;
  const CurvePoint p[] = {
      {dy, fy}, {d_soft, f_res}, {d_soft + (d_soft - dy), f_res}};
  return Curve::FromPoints(p);
}

Curve CrushPlateauCurve(double k, double f_plateau, double d_dense,
                        double k_dense) {
  const double dp = f_plateau / k;
  const double tail = d_dense - dp;
  const CurvePoint p[] = {{dp, f_plateau},
                          {d_dense, f_plateau},
                          {d_dense + tail, f_plateau + k_dense * tail}};
  return Curve::FromPoints(p);
}

Curve GapCurve(double gap, double k) {
  if (gap == 0.0) {
    Curve c = Curve::Linear(k);
    c.set_nonlinear_elastic(true);
    return c;
  }
  const CurvePoint p[] = {{gap, 0.0}, {2.0 * gap, k * gap}};
  Curve c = Curve::FromPoints(p);
  c.set_nonlinear_elastic(true);
  return c;
}

Curve TensionOnlyCurve(double k) {
  const CurvePoint p[] = {{-1.0, 0.0}, {0.0, 0.0}, {1.0, k}};
  Curve c = Curve::FromPointsAsGiven(p);
  c.set_nonlinear_elastic(true);
  return c;
}

Curve CompressionOnlyCurve(double k) {
  const CurvePoint p[] = {{-1.0, -k}, {0.0, 0.0}, {1.0, 0.0}};
  Curve c = Curve::FromPointsAsGiven(p);
  c.set_nonlinear_elastic(true);
  return c;
}

namespace {

struct StandardSpec {
  const char* name;
  std::vector<std::string> params;
};

const std::vector<StandardSpec>& Standards() {
  static const std::vector<StandardSpec> kSpecs = {
      {"elastic_plastic", {"k", "Fy"}},
      {"bilinear", {"k", "Fy", "k2"}},
      {"softening", {"k", "Fy", "d_soft", "F_res"}},
      {"crush_plateau", {"k", "F_plateau", "d_dense", "k_dense"}},
      {"gap", {"gap", "k"}},
      {"tension_only", {"k"}},
      {"compression_only", {"k"}},
  };
  return kSpecs;
}

const StandardSpec* FindStandard(std::string_view name) {
  for (const auto& s : Standards()) {
    if (name == s.name) return &s;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> StandardCurveNames() {
  std::vector<std::string> out;
  for (const auto& s : Standards()) out.push_back(s.name);
  return out;
}

std::vector<std::string> StandardCurveParamNames(std::string_view name) {
  const StandardSpec* s = FindStandard(name);
  return s ? s->params : std::vector<std::string>{};
}

namespace {
Curve BuildStandardCurve(std::string_view name, const CurveParams& params);
}  // namespace

std::vector<CurveIssue> ValidateStandardCurve(std::string_view name,
                                              const CurveParams& params,
                                              std::string_view base) {
  std::vector<CurveIssue> issues;
  const StandardSpec* spec = FindStandard(name);
  if (!spec) {
    std::string known;
    for (const auto& s : Standards()) known += std::string(known.empty() ? "" : ", ") + s.name;
    issues.push_back({"/type", "unknown standard curve \"" + std::string(name) +
                                   "\" (known: " + known + ")"});
    return issues;
  }
  std::string expected;
  for (const auto& p : spec->params) expected += (expected.empty() ? "" : ", ") + p;
  auto path = [&](std::string_view p) { return std::string(base) + "/" + std::string(p); };
  for (const auto& [key, value] : params) {
    if (std::find(spec->params.begin(), spec->params.end(), key) ==
        spec->params.end()) {
      issues.push_back({path(key), "unknown parameter for \"" +
                                       std::string(name) + "\" (expected " +
                                       expected + ")"});
    } else if (!std::isfinite(value)) {
      issues.push_back({path(key), "must be finite"});
    } else if (!MagnitudeOk(value)) {
      issues.push_back({path(key), kMagnitudeMessage});
    }
  }
  for (const auto& p : spec->params) {
    if (params.find(p) == params.end()) {
      issues.push_back({path(p), "missing required parameter"});
    }
  }
  // Missing or non-finite values read as NaN; every check below skips NaN,
  // so each present value is still checked on its own.
  auto get = [&](const char* p) {
    auto it = params.find(p);
    return it == params.end() || !std::isfinite(it->second)
               ? std::numeric_limits<double>::quiet_NaN()
               : it->second;
  };
  auto positive = [&](const char* p) {
    const double v = get(p);
    if (std::isnan(v)) return false;
    if (!(v > 0.0)) {
      issues.push_back({path(p), "must be > 0, got " + Num(v)});
      return false;
    }
    return true;
  };
  auto non_negative = [&](const char* p) {
    const double v = get(p);
    if (!std::isnan(v) && v < 0.0) {
      issues.push_back({path(p), "must be >= 0, got " + Num(v)});
    }
  };
  const std::string_view n = name;
  if (n == "tension_only" || n == "compression_only") {
    positive("k");
  } else if (n == "gap") {
    positive("k");
    non_negative("gap");
  } else if (n == "crush_plateau") {
    const bool ok = positive("k") & positive("F_plateau");
    if (ok && !std::isnan(get("d_dense")) &&
        !(get("d_dense") > get("F_plateau") / get("k"))) {
      issues.push_back(
          {path("d_dense"), "must be > F_plateau/k = " +
                                Num(get("F_plateau") / get("k")) + ", got " +
                                Num(get("d_dense"))});
    }
    non_negative("k_dense");
  } else {
    const bool ok = positive("k") & positive("Fy");
    if (n == "bilinear" && ok && !std::isnan(get("k2")) &&
        !(get("k2") >= 0.0 && get("k2") <= get("k"))) {
      issues.push_back({path("k2"), "must be in [0, k = " + Num(get("k")) +
                                        "], got " + Num(get("k2"))});
    }
    if (n == "softening" && ok) {
      if (!std::isnan(get("d_soft")) && !(get("d_soft") > get("Fy") / get("k"))) {
        issues.push_back({path("d_soft"), "must be > Fy/k = " +
                                              Num(get("Fy") / get("k")) +
                                              ", got " + Num(get("d_soft"))});
      }
      if (!std::isnan(get("F_res")) &&
          !(get("F_res") >= 0.0 && get("F_res") <= get("Fy"))) {
        issues.push_back({path("F_res"), "must be in [0, Fy = " +
                                             Num(get("Fy")) + "], got " +
                                             Num(get("F_res"))});
      }
    }
  }
  // Each parameter can be in range while a point the curve derives from
  // them is not (crush_plateau's last load F + k_dense (d_dense - F/k) past
  // the magnitude bound, a yield deflection F/k below it): build the curve
  // and report what its points fail, so that a curve that validates is one
  // that can be made (the fuzzer found the gap: fuzz/regressions/curve/).
  if (issues.empty()) {
    try {
      (void)BuildStandardCurve(name, params);
    } catch (const std::invalid_argument& e) {
      std::string why = e.what();  // "what\n  issue\n  issue": one line
      for (size_t at; (at = why.find("\n  ")) != std::string::npos;) why.replace(at, 3, "; ");
      issues.push_back({std::string(base),
                        "these parameters give a curve with points out of range (" + why + ")"});
    }
  }
  return issues;
}

Curve MakeStandardCurve(std::string_view name, const CurveParams& params) {
  auto issues = ValidateStandardCurve(name, params);
  if (!issues.empty()) ThrowIssues("invalid standard curve", issues);
  return BuildStandardCurve(name, params);
}

namespace {

// The curve of a standard name whose parameters passed their own checks.
// Throws std::invalid_argument when the points it derives from them are
// not a valid curve (ValidateStandardCurve reports that as an issue).
Curve BuildStandardCurve(std::string_view name, const CurveParams& params) {
  auto get = [&](const char* p) { return params.find(p)->second; };
  if (name == "elastic_plastic") return ElasticPlasticCurve(get("k"), get("Fy"));
  if (name == "bilinear") return BilinearCurve(get("k"), get("Fy"), get("k2"));
  if (name == "softening") {
    return SofteningCurve(get("k"), get("Fy"), get("d_soft"), get("F_res"));
  }
  if (name == "crush_plateau") {
    return CrushPlateauCurve(get("k"), get("F_plateau"), get("d_dense"),
                             get("k_dense"));
  }
  if (name == "gap") return GapCurve(get("gap"), get("k"));
  if (name == "tension_only") return TensionOnlyCurve(get("k"));
  return CompressionOnlyCurve(get("k"));
}

}  // namespace

std::vector<CurveIssue> ValidateCurveStiffness(const Curve& curve, double k) {
  std::vector<CurveIssue> issues;
  const double tol = k * (1.0 + 1e-9);
  for (int i = 0; i + 1 < curve.size(); ++i) {
    const CurvePoint a = curve.point(i), b = curve.point(i + 1);
    if (b.d == a.d) continue;
    const double s = (b.f - a.f) / (b.d - a.d);
    if (s > tol) {
      issues.push_back({"", "segment d in [" + Num(a.d) + ", " + Num(b.d) +
                                "]: slope " + Num(s) +
                                " exceeds the elastic stiffness " + Num(k) +
                                " (KR > 1); unloading would return more "
                                "energy than loading absorbed"});
    }
  }
  return issues;
}

}  // namespace openkrash
