#include "engine/curve.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <vector>

namespace openkrash {
namespace {


bool HasIssue(const std::vector<CurveIssue>& issues, const std::string& where,
              const std::string& fragment) {
  for (const auto& i : issues) {
    if (i.where == where && i.message.find(fragment) != std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST_CASE("a curve given for d >= 0 is odd: F(-d) = -F(d)", "[curve]") {
  const CurvePoint p[] = {{0.01, 1000.0}, {0.05, 1500.0}, {0.2, 1600.0}};
  const Curve c = Curve::FromPoints(p);
  REQUIRE(c.mirrored());
  for (double d : {0.0, 0.003, 0.01, 0.03, 0.05, 0.1, 0.2, 0.5}) {
    CHECK(c.Load(-d) == -c.Load(d));
  }
  CHECK(c.Load(0.03) == Approx(1250.0).epsilon(1e-14));
  CHECK(c.MinD() == -0.2);
  CHECK(c.MaxD() == 0.2);
}

TEST_CASE("beyond the last point the load follows the last slope, or holds "
          "when asked",
          "[curve]") {
  const CurvePoint p[] = {{0.01, 1000.0}, {0.05, 1400.0}};
  const Curve slope = Curve::FromPoints(p);
  const Curve hold = Curve::FromPoints(p, Curve::Extrapolation::kHoldLoad);
  CHECK(slope.Load(0.15) == Approx(2400.0).epsilon(1e-14));
  CHECK(slope.Load(-0.15) == Approx(-2400.0).epsilon(1e-14));
  CHECK(slope.Slope(0.15) == Approx(1e4).epsilon(1e-14));
  CHECK(hold.Load(0.15) == 1400.0);
  CHECK(hold.Load(-0.15) == -1400.0);
  CHECK(hold.Slope(0.15) == 0.0);
}

TEST_CASE("a falling end segment is extrapolated down to zero load, never "
          "through it",
          "[curve]") {
  const CurvePoint p[] = {{0.01, 1000.0}, {0.03, 500.0}};  // zero at 0.05
  const Curve c = Curve::FromPoints(p);
  CHECK(c.Load(0.04) == Approx(250.0));
  CHECK(c.Load(0.2) == 0.0);
  CHECK(c.Load(-0.2) == 0.0);
  CHECK(c.Slope(0.2) == 0.0);
  CHECK(c.Integral(0.2) == Approx(5.0 + 15.0 + 5.0));
}

TEST_CASE("at a breakpoint the slope is that of the segment on the side of "
          "motion",
          "[curve]") {
  const CurvePoint p[] = {{0.01, 1000.0}, {0.05, 1400.0}};
  const Curve c = Curve::FromPoints(p);
  CHECK(c.Slope(0.01, +1) == Approx(1e4));
  CHECK(c.Slope(0.01, -1) == Approx(1e5));
  CHECK(c.Slope(-0.01, -1) == Approx(1e4));
  CHECK(c.Slope(-0.01, +1) == Approx(1e5));
  CHECK(c.InitialSlope() == Approx(1e5));
  CHECK(c.Slope(0.02) == Approx(1e4));
}

TEST_CASE("a curve with points on both sides of 0 is used as given",
          "[curve]") {
  const CurvePoint p[] = {{-0.02, -500.0}, {-0.01, -400.0}, {0.0, 0.0},
                          {0.01, 1000.0}};
  const Curve c = Curve::FromPoints(p);
  CHECK_FALSE(c.mirrored());
  CHECK(c.Load(-0.005) == Approx(-200.0));
  CHECK(c.Load(0.005) == Approx(500.0));
  CHECK(c.Load(-0.03) == Approx(-600.0));
}

TEST_CASE("FromPair uses the tension curve for d >= 0 and the compression "
          "curve for d < 0",
          "[curve]") {
  const CurvePoint t[] = {{0.01, 1000.0}, {0.1, 1000.0}};
  const CurvePoint cpos[] = {{0.01, 300.0}, {0.1, 300.0}};  // magnitudes
  const Curve pair = Curve::FromPair(Curve::FromPoints(t),
                                     Curve::FromPoints(cpos));
  CHECK(pair.Load(0.05) == Approx(1000.0));
  CHECK(pair.Load(-0.05) == Approx(-300.0));
  CHECK(pair.Load(-0.005) == Approx(-150.0));
  CHECK(pair.Load(0.005) == Approx(500.0));
  CHECK(pair.Load(-1.0) == Approx(-300.0));
}

TEST_CASE("a KR table integrates to F = ∫ KR k dd, exactly at every table "
          "point",
          "[curve]") {
  const double k = 2e5;
  SECTION("KR = 1 everywhere is the elastic line") {
    const CurvePoint kr[] = {{0.0, 1.0}, {0.1, 1.0}};
    const Curve c = Curve::FromKrTable(kr, k);
    for (double d : {-0.3, -0.05, 0.0, 0.02, 0.1, 0.4}) {
      CHECK(c.Load(d) == Approx(k * d).margin(1e-9));
    }
  }
  SECTION("KR ramping linearly gives a parabola") {
    // KR = 1 - 10 d on [0, 0.05], then 0.5: F = k (d - 5 d^2), then linear.
    const CurvePoint kr[] = {{0.0, 1.0}, {0.05, 0.5}};
    const Curve c = Curve::FromKrTable(kr, k);
    const double f05 = k * (0.05 - 5.0 * 0.05 * 0.05);
    CHECK(c.Load(0.05) == Approx(f05).epsilon(1e-12));
    CHECK(c.Load(-0.05) == Approx(-f05).epsilon(1e-12));
    // Between nodes the polygon is within h^2 k |dKR/dd| / 8 of the parabola.
    const double h = 0.05 / Curve::kKrSubdivisions;
    const double exact = k * (0.03 - 5.0 * 0.03 * 0.03);
    CHECK(std::fabs(c.Load(0.03) - exact) <= k * 10.0 * h * h / 8.0 + 1e-9);
    CHECK(c.Load(0.15) == Approx(f05 + 0.5 * k * 0.1).epsilon(1e-12));
    CHECK(c.Slope(0.15) == Approx(0.5 * k).epsilon(1e-12));
  }
  SECTION("KR before the first point equals the first value") {
    const CurvePoint kr[] = {{0.02, 0.5}, {0.04, 0.5}};
    const Curve c = Curve::FromKrTable(kr, k);
    CHECK(c.Load(0.01) == Approx(0.5 * k * 0.01));
  }
}

TEST_CASE("standard curves follow their documented formulas", "[curve]") {
  const double k = 1e6, fy = 1e4, dy = fy / k;
  SECTION("elastic_plastic") {
    const Curve c = MakeStandardCurve("elastic_plastic", {{"k", k}, {"Fy", fy}});
    CHECK(c.Load(0.5 * dy) == Approx(0.5 * fy));
    CHECK(c.Load(100 * dy) == Approx(fy));
    CHECK(c.Load(-100 * dy) == Approx(-fy));
  }
  SECTION("bilinear") {
    const Curve c =
        MakeStandardCurve("bilinear", {{"k", k}, {"Fy", fy}, {"k2", 0.1 * k}});
    CHECK(c.Load(dy) == Approx(fy));
    CHECK(c.Load(11 * dy) == Approx(fy + 0.1 * k * 10 * dy));
  }
  SECTION("softening") {
    const Curve c = MakeStandardCurve(
        "softening", {{"k", k}, {"Fy", fy}, {"d_soft", 0.05}, {"F_res", 2e3}});
    CHECK(c.Load(dy) == Approx(fy));
    CHECK(c.Load(0.5 * (dy + 0.05)) == Approx(0.5 * (fy + 2e3)));
    CHECK(c.Load(0.5) == Approx(2e3));
  }
  SECTION("crush_plateau") {
    const Curve c = MakeStandardCurve(
        "crush_plateau",
        {{"k", k}, {"F_plateau", fy}, {"d_dense", 0.1}, {"k_dense", 5e5}});
    CHECK(c.Load(0.05) == Approx(fy));
    CHECK(c.Load(0.3) == Approx(fy + 5e5 * 0.2));
  }
  SECTION("gap") {
    const Curve c = MakeStandardCurve("gap", {{"gap", 0.01}, {"k", k}});
    CHECK(c.Load(0.005) == 0.0);
    CHECK(c.Load(0.03) == Approx(k * 0.02));
    CHECK(c.Load(-0.03) == Approx(-k * 0.02));
    CHECK(c.nonlinear_elastic());
  }
  SECTION("tension_only and compression_only") {
    const Curve t = MakeStandardCurve("tension_only", {{"k", k}});
    const Curve c = MakeStandardCurve("compression_only", {{"k", k}});
    CHECK(t.Load(0.02) == Approx(k * 0.02));
    CHECK(t.Load(-5.0) == 0.0);
    CHECK(c.Load(-0.02) == Approx(-k * 0.02));
    CHECK(c.Load(5.0) == 0.0);
  }
}

TEST_CASE("the integral of the polygon is exact", "[curve]") {
  const Curve c = ElasticPlasticCurve(1e6, 1e4);  // dy = 0.01
  CHECK(c.Integral(0.01) == Approx(50.0));
  CHECK(c.Integral(0.11) == Approx(50.0 + 1e4 * 0.1));
  CHECK(c.Integral(-0.11) == Approx(50.0 + 1e4 * 0.1));
}

TEST_CASE("FirstReach finds the first point of a given load, or the peak",
          "[curve]") {
  const Curve c = SofteningCurve(1e6, 1e4, 0.05, 2e3);  // peak at 0.01
  auto r = c.FirstReach(0.0, 5e3, +1);
  CHECK(r.reached);
  CHECK(r.u == Approx(0.005));
  r = c.FirstReach(0.0, 2e4, -1);
  CHECK_FALSE(r.reached);
  CHECK(r.u == Approx(-0.01));
  CHECK(r.f == Approx(-1e4));
  r = c.FirstReach(0.03, 5e3, +1);  // already past it: load 6e3 there
  CHECK(r.reached);
  CHECK(r.u == 0.03);
  CHECK(r.f == Approx(6e3));
  r = c.FirstReach(0.03, 7e3, +1);  // only falls from here: best is u_from
  CHECK_FALSE(r.reached);
  CHECK(r.u == Approx(0.03));
}

TEST_CASE("point validation names the index of every bad point", "[curve]") {
  SECTION("deflection must increase") {
    const CurvePoint p[] = {{0.01, 1.0}, {0.03, 2.0}, {0.03, 3.0}, {0.02, 4.0}};
    const auto issues = ValidateCurvePoints(p, CurveKind::kLoadDeflection);
    CHECK(HasIssue(issues, "/points/2/0", "deflection must increase, got 0.03 after 0.03"));
    CHECK(HasIssue(issues, "/points/3/0", "deflection must increase, got 0.02 after 0.03"));
    REQUIRE(!issues.empty());
    CHECK(issues.back().ToString() ==
          "points[3][0]: deflection must increase, got 0.02 after 0.03");
    CHECK_THROWS_AS(Curve::FromPoints(p), std::invalid_argument);
  }
  SECTION("KR must be >= 0") {
    const CurvePoint p[] = {{0.0, 1.0}, {0.1, -0.2}};
    CHECK(HasIssue(ValidateCurvePoints(p, CurveKind::kKr), "/points/1/1",
                   "KR must be >= 0, got -0.2"));
  }
  SECTION("crush loads >= 0, crush non-decreasing, repeats allowed") {
    const CurvePoint bad[] = {{0.0, 0.0}, {0.1, -5.0}, {0.05, 1.0}};
    const auto issues = ValidateCurvePoints(bad, CurveKind::kCrush);
    CHECK(HasIssue(issues, "/points/1/1", "load must be >= 0"));
    CHECK(HasIssue(issues, "/points/2/0", "crush must not decrease"));
    const CurvePoint step[] = {{0.0, 0.0}, {0.01, 100.0}, {0.01, 50.0}, {0.2, 50.0}};
    CHECK(ValidateCurvePoints(step, CurveKind::kCrush).empty());
    const Curve c = Curve::FromPointsAsGiven(step);
    CHECK(c.Load(0.01 - 1e-12) == Approx(100.0).epsilon(1e-6));
    CHECK(c.Load(0.01) == 50.0);
  }
  SECTION("a mirrored curve passes through the origin; loads follow d") {
    const CurvePoint p[] = {{0.0, 5.0}, {0.1, -1.0}};
    const auto issues = ValidateCurvePoints(p, CurveKind::kLoadDeflection);
    CHECK(HasIssue(issues, "/points/0/1", "must pass through (0, 0)"));
    CHECK(HasIssue(issues, "/points/1/1", "sign of the deflection"));
  }
  SECTION("empty and non-finite") {
    CHECK(HasIssue(ValidateCurvePoints({}, CurveKind::kKr), "/points",
                   "at least one point"));
    const CurvePoint p[] = {{NAN, 1.0}};
    CHECK(HasIssue(ValidateCurvePoints(p, CurveKind::kLoadDeflection),
                   "/points/0/0", "finite"));
  }
  SECTION("the pointer base is the caller's") {
    const CurvePoint p[] = {{0.02, 1.0}, {0.01, 2.0}};
    CHECK(HasIssue(ValidateCurvePoints(p, CurveKind::kLoadDeflection, "/table"),
                   "/table/1/0", "increase"));
  }
}

TEST_CASE("numbers of a magnitude beyond 1e50 or below 1e-50 are refused, so a curve's arithmetic stays finite",
          "[curve]") {
  // The fuzzer's findings (fuzz/README.md): a crush_plateau with loads of
  // 6e229 integrated to inf - inf = NaN at d = 0; a tension_only k of
  // 2.4e-314 reached a load of 0.05 only at u = inf.
  const CurvePoint p[] = {{0.0, 0.0}, {1e224, 5e229}};
  CHECK(HasIssue(ValidateCurvePoints(p, CurveKind::kLoadDeflection), "/points/1/0", "within 1e-50 to 1e50"));
  CHECK(HasIssue(ValidateCurvePoints(p, CurveKind::kLoadDeflection), "/points/1/1", "within 1e-50 to 1e50"));
  CHECK(HasIssue(ValidateStandardCurve("elastic_plastic", {{"k", 1.0}, {"Fy", 6.2e229}}), "/params/Fy",
                 "within 1e-50 to 1e50"));
  CHECK(HasIssue(ValidateStandardCurve("tension_only", {{"k", 2.4303147067890518e-314}}), "/params/k",
                 "within 1e-50 to 1e50"));
  const CurvePoint tiny[] = {{0.0, 0.0}, {1e-60, 1.0}};
  CHECK(HasIssue(ValidateCurvePoints(tiny, CurveKind::kLoadDeflection), "/points/1/0", "within 1e-50 to 1e50"));
  // At the bounds, loads, slopes, integrals and reaches are finite out to
  // four times the curve's extent.
  const CurvePoint steep[] = {{0.0, 0.0}, {1e-50, 1e50}, {1e50, 1e50}};
  REQUIRE(ValidateCurvePoints(steep, CurveKind::kLoadDeflection).empty());
  const Curve c = Curve::FromPoints(steep);
  for (double d : {0.0, 1e-50, 1.0, 1e50, 4e50, -4e50}) {
    INFO(d);
    CHECK(std::isfinite(c.Load(d)));
    CHECK(std::isfinite(c.Integral(d)));
    CHECK(std::isfinite(c.Slope(d, +1)));
  }
  const Curve soft = TensionOnlyCurve(1e-50);
  const Curve::Reach r = soft.FirstReach(0.0, 1e50, +1);
  CHECK(std::isfinite(r.u));
  CHECK(std::isfinite(r.f));
}

TEST_CASE("standard-curve validation names the bad parameter", "[curve]") {
  auto issues = ValidateStandardCurve("bilinear", {{"k", -1.0}, {"Fy", 1.0}});
  CHECK(HasIssue(issues, "/params/k", "must be > 0, got -1"));
  CHECK(HasIssue(issues, "/params/k2", "missing required parameter"));
  issues = ValidateStandardCurve("gap", {{"gap", 0.1}, {"k", 1.0}, {"kk", 2.0}});
  CHECK(HasIssue(issues, "/params/kk", "unknown parameter"));
  issues = ValidateStandardCurve("softening",
                                 {{"k", 1e6}, {"Fy", 1e4}, {"d_soft", 0.001},
                                  {"F_res", 2e4}},
                                 "");
  CHECK(HasIssue(issues, "/d_soft", "must be > Fy/k"));
  CHECK(HasIssue(issues, "/F_res", "must be in [0, Fy"));
  CHECK(HasIssue(ValidateStandardCurve("spline", {}), "/type", "unknown standard curve"));
  CHECK_THROWS_AS(MakeStandardCurve("bilinear", {{"k", 1.0}}), std::invalid_argument);
  for (const auto& name : StandardCurveNames()) {
    CurveParams params;
    for (const auto& p : StandardCurveParamNames(name)) params[p] = 1.0;
    if (name == "softening") params["d_soft"] = 2.0;
    if (name == "crush_plateau") params["d_dense"] = 2.0;
    if (name == "bilinear") params["k2"] = 0.5;
    CHECK(ValidateStandardCurve(name, params).empty());
  }
}

TEST_CASE("curve stiffness check flags segments steeper than the elastic k",
          "[curve]") {
  const Curve c = CrushPlateauCurve(1e6, 1e4, 0.1, 5e6);
  CHECK(ValidateCurveStiffness(c, 1e6).size() == 2);  // both dense tails
  CHECK(ValidateCurveStiffness(ElasticPlasticCurve(1e6, 1e4), 1e6).empty());
}


TEST_CASE("a standard curve whose parameters are each in range but whose derived points are not is refused by validation, never at construction") {
  // fuzz/regressions/curve/crush-plateau-derived-load-past-1e50: every
  // parameter within the 1e-50..1e50 bound, but the last point's load
  // F + k_dense (d_dense - F/k) is 2.7e80.
  const CurveParams p = {{"k", 941176.4705882353},
                         {"F_plateau", 1.6525713066466281e+40},
                         {"d_dense", 1.6525713066466281e+40},
                         {"k_dense", 1.6525713066466281e+40}};
  const auto issues = ValidateStandardCurve("crush_plateau", p, "/curves/pad");
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].where == "/curves/pad");
  CHECK(issues[0].message.find("points out of range") != std::string::npos);
  CHECK_THROWS_AS(MakeStandardCurve("crush_plateau", p), std::invalid_argument);
  // The same shape at ordinary magnitudes validates and builds.
  const CurveParams ok = {{"k", 1e6}, {"F_plateau", 1e4}, {"d_dense", 0.1}, {"k_dense", 1e7}};
  CHECK(ValidateStandardCurve("crush_plateau", ok, "").empty());
  CHECK(MakeStandardCurve("crush_plateau", ok).Load(0.05) == Approx(1e4));
}

}  // namespace
}  // namespace openkrash

// Load and Slope (both LoadAndSlope) against a plain reading of the
// polygon written here: a linear scan for the segment, the slope of a
// segment from its end points, the ends extrapolated or held. Between,
// exactly on and beyond the breakpoints, on a vertical step (two points at
// one deflection, where the slope depends on the side of motion), at 0,
// both directions. Tolerance 1e-12 of the load scale: the same formulas,
// at most an operation in another order.
TEST_CASE("Load and Slope read the polygon: segments, breakpoints, steps and ends", "[curve]") {
  using openkrash::Curve;
  using openkrash::CurvePoint;
  const CurvePoint step[] = {{0.0, 0.0}, {0.01, 1000.0}, {0.02, 1200.0}, {0.02, 800.0},
                             {0.05, 900.0}};
  const CurvePoint both[] = {{-0.02, -500.0}, {-0.01, -400.0}, {0.0, 0.0}, {0.01, 1000.0}};
  const CurvePoint one[] = {{0.01, 1000.0}};
  std::vector<Curve> curves = {Curve::FromPointsAsGiven(step),
                               Curve::FromPointsAsGiven(step, Curve::Extrapolation::kHoldLoad),
                               Curve::FromPoints(both), Curve::FromPoints(one), Curve::Linear(3e5)};
  int checked = 0;
  for (const Curve& c : curves) {
    const int n = c.size();
    REQUIRE(n >= 2);
    auto seg_slope = [&](int j) {
      const CurvePoint a = c.point(j), b = c.point(j + 1);
      return b.d > a.d ? (b.f - a.f) / (b.d - a.d) : 0.0;
    };
    const double s_low = c.hold_low() ? 0.0 : seg_slope(0);
    const double s_high = c.hold_high() ? 0.0 : seg_slope(n - 2);
    // Last breakpoint with d_i <= x (strict: d_i < x), or -1.
    auto last = [&](double x, bool strict) {
      int i = -1;
      for (int k = 0; k < n; ++k)
        if (strict ? c.point(k).d < x : c.point(k).d <= x) i = k;
      return i;
    };
    auto slope_at = [&](int j) { return j < 0 ? s_low : j >= n - 1 ? s_high : seg_slope(j); };
    std::vector<double> xs = {0.0, -0.0, 1e-9, -1e-9, 1.0, -1.0, 0.035, -0.035};
    for (int k = 0; k < n; ++k) xs.push_back(c.point(k).d), xs.push_back(-c.point(k).d);
    for (int k = 0; k <= 200; ++k) xs.push_back(-0.1 + 0.001 * k);
    for (double x : xs) {
      const int i = last(x, false);
      double f_ref;
      if (i < 0) f_ref = c.point(0).f + s_low * (x - c.point(0).d);
      else if (i == n - 1) f_ref = c.point(n - 1).f + s_high * (x - c.point(n - 1).d);
      else f_ref = c.point(i).f + seg_slope(i) * (x - c.point(i).d);
      INFO("x " << x);
      CHECK(c.Load(x) == Approx(f_ref).margin(1e-12 * 1e3));
      CHECK(c.Slope(x, +1) == Approx(slope_at(i)).margin(1e-12 * 1e5));
      CHECK(c.Slope(x, -1) == Approx(slope_at(last(x, true))).margin(1e-12 * 1e5));
      double s1 = 0, s2 = 0;
      const double f1 = c.LoadAndSlope(x, -1, &s1), f2 = c.LoadAndSlope(x, +1, &s2);
      CHECK(f1 == c.Load(x));
      CHECK(f2 == c.Load(x));
      ++checked;
    }
  }
  CHECK(checked > 5 * 200);
}

// The search hint never changes a result: a random walk over a curve with
// a vertical step, small steps and jumps, both directions, the hint kept
// between calls and, on every tenth call, replaced by a value that is
// wrong or out of range.
TEST_CASE("LoadAndSlope with a hint gives what it gives without", "[curve]") {
  using openkrash::Curve;
  using openkrash::CurvePoint;
  const CurvePoint step[] = {{0.0, 0.0}, {0.01, 1000.0}, {0.02, 1200.0}, {0.02, 800.0},
                             {0.05, 900.0}};
  const Curve c = Curve::FromPointsAsGiven(step);
  uint64_t seed = 99;
  auto uniform = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  int hint = -7, hits = 0;
  double d = 0.0;
  const int bad[] = {-7, 1000, 2147483647, -2147483647, 3, 0};
  for (int i = 0; i < 20000; ++i) {
    d += uniform() < 0.05 ? 0.2 * (uniform() - 0.5) : 0.002 * (uniform() - 0.5);
    if (uniform() < 0.02) d = 0.02;  // exactly on the vertical step
    if (i % 10 == 9) hint = bad[(i / 10) % 6];
    const int dir = uniform() < 0.5 ? +1 : -1;
    const int before = hint;
    double s1 = 0, s2 = 0;
    const double f1 = c.LoadAndSlope(d, dir, &s1, &hint);
    const double f2 = c.LoadAndSlope(d, dir, &s2);
    hits += before == hint;
    INFO("step " << i << " d " << d << " hint " << before);
    REQUIRE(std::memcmp(&f1, &f2, sizeof f1) == 0);
    REQUIRE(std::memcmp(&s1, &s2, sizeof s1) == 0);
  }
  // Mostly small steps: the hint was mostly right.
  CHECK(hits > 10000);
}
