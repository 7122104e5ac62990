#pragma once
// Load-deflection curves shared by beams (KR per direction) and external
// crush springs.
//
// A Curve is a piecewise-linear table F(d) stored as breakpoints d_0 <= d_1 <=
// ... <= d_{n-1} with loads f_i. Between breakpoints the load is interpolated
// linearly; beyond the ends it is extrapolated with the slope of the end
// segment (Extrapolation::kLastSlope, the default) or held at the end load
// (Extrapolation::kHoldLoad). An end segment whose slope would carry the load
// through zero (softening to nothing) is extrapolated only down to zero load
// and held there, so the load never changes sign beyond the table. Evaluation is a binary search, O(log n), and
// never allocates: the engine calls Load/Slope every step for every beam
// direction and spring.
//
// Repeated deflections (d_i == d_{i+1}) are a vertical step in load; they are
// accepted only for crush curves (see ValidateCurvePoints). The curve is
// right-continuous there: Load(d_i) is the upper value f_{i+1}.
//
// Symmetry: a table whose points all have d >= 0 is mirrored for negative
// deflection, F(-d) = -F(d) (docs/curves.md); the origin is added when absent. A table
// with points on both sides of 0 is used as given (unsymmetrical beam), and
// FromPair joins a tension curve (used for d >= 0) and a compression curve
// (used for d < 0).
//
// KR tables (type "kr"): points [d, KR] with KR >= 0 are converted to loads by
// integrating F(d) = ∫_0^d KR(s) k ds with KR interpolated linearly between
// points and held constant beyond the ends (before the first point KR equals
// the first value). Where KR varies, each interval is split into
// kKrSubdivisions pieces whose end loads are the exact integral, so the
// resulting polygon passes through the exact F at every node.
//
// Standard curves (docs/curves.md has the plots); all are mirrored for d < 0
// except tension_only and compression_only, and dy = Fy/k:
//   elastic_plastic {k, Fy}:          F = k d (d <= dy), Fy beyond.
//   bilinear {k, Fy, k2}:             F = k d (d <= dy), Fy + k2 (d - dy) beyond.
//   softening {k, Fy, d_soft, F_res}: F = k d (d <= dy), linear from (dy, Fy)
//                                     to (d_soft, F_res), F_res beyond.
//   crush_plateau {k, F_plateau, d_dense, k_dense}:
//                                     F = k d up to dp = F_plateau/k, F_plateau
//                                     to d_dense, F_plateau + k_dense (d -
//                                     d_dense) beyond (densification).
//   gap {gap, k}:                     F = 0 for |d| <= gap, k (|d| - gap) sign(d)
//                                     beyond.
//   tension_only {k}:                 F = k d for d >= 0, 0 for d < 0.
//   compression_only {k}:             F = k d for d <= 0, 0 for d > 0.
// gap, tension_only and compression_only are marked nonlinear-elastic: a
// hysteresis state unloads along the curve itself (no plastic set), because a
// slack or one-sided member does not yield when it goes slack.
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace openkrash {

// One table row: deflection and load (for a KR table, f holds KR).
struct CurvePoint {
  double d;
  double f;
};

// What a table holds; decides the validation rules.
enum class CurveKind {
  kLoadDeflection,  // [d, F], d strictly increasing, F d >= 0
  kKr,              // [d, KR], d strictly increasing, KR >= 0
  kCrush,           // [d, F], d >= 0 non-decreasing, F >= 0
};

// One problem found in user input. `where` is a JSON Pointer relative to the
// curve object ("/points/3/0", "/params/Fy"), so the compiler prepends the
// curve's own pointer; ToString() gives "points[3]: ..." for humans.
struct CurveIssue {
  std::string where;
  std::string message;
  std::string ToString() const;
};

// Every problem of a table, in point order. Every number must be 0 or of
// a magnitude within 1e-50 to 1e50 (so that slopes, areas and the points
// where a slope reaches a load stay finite); standard-curve parameters too. Empty means the table is usable
// by Curve::FromPoints (kLoadDeflection), FromKrTable (kKr) or
// FromPointsAsGiven (kCrush).
// `base` is the pointer of the points array relative to the curve object.
std::vector<CurveIssue> ValidateCurvePoints(std::span<const CurvePoint> points,
                                            CurveKind kind,
                                            std::string_view base = "/points");

class Curve {
 public:
  enum class Extrapolation { kLastSlope, kHoldLoad };

  // The zero curve: F = 0 everywhere.
  Curve() = default;

  // Load-deflection table; mirrored if all d >= 0. Throws
  // std::invalid_argument on a table ValidateCurvePoints would reject.
  static Curve FromPoints(std::span<const CurvePoint> points,
                          Extrapolation extrapolation = Extrapolation::kLastSlope);
  // Table used exactly as given, never mirrored (crush curves).
  static Curve FromPointsAsGiven(
      std::span<const CurvePoint> points,
      Extrapolation extrapolation = Extrapolation::kLastSlope);
  // KR table [d, KR] times elastic stiffness k (> 0), integrated to loads.
  static constexpr int kKrSubdivisions = 16;
  static Curve FromKrTable(std::span<const CurvePoint> kr_points, double k,
                           Extrapolation extrapolation = Extrapolation::kLastSlope);
  // tension for d >= 0, compression for d < 0 (a one-sided compression table
  // with positive magnitudes is mirrored first, so both conventions work).
  // Both must give the same load at d = 0.
  static Curve FromPair(const Curve& tension, const Curve& compression);
  // F = k d.
  static Curve Linear(double k);

  double Load(double d) const;
  // Slope of the segment containing d. At a breakpoint, direction >= 0 takes
  // the segment to the right (motion towards +d), direction < 0 the one to
  // the left. Beyond the ends: the extrapolation slope (0 when held).
  double Slope(double d, int direction = +1) const;
  // Load(d) and Slope(d, direction) from one search of the breakpoints
  // (the hysteresis asks for both at every loading step; Load and Slope
  // are this with the other number dropped). `hint` (may be null) caches where the last call
  // found d; a caller that moves in small steps passes the same int every
  // time and the search is two comparisons. Any value of *hint gives the
  // same result (it is checked, then replaced).
  double LoadAndSlope(double d, int direction, double* slope, int* hint = nullptr) const;
  // Slope of the segment containing 0+.
  double InitialSlope() const { return Slope(0.0, +1); }
  // Largest slope of any segment (and extrapolation) with d >= 0.
  double MaxSlopePositive() const;
  // ∫_0^d F(s) ds, exact for the polygon (negative for d < 0 when F is odd).
  double Integral(double d) const;

  double MinD() const { return d_.empty() ? 0.0 : d_.front(); }
  double MaxD() const { return d_.empty() ? 0.0 : d_.back(); }
  int size() const { return static_cast<int>(d_.size()); }
  CurvePoint point(int i) const { return {d_[i], f_[i]}; }
  bool mirrored() const { return mirrored_; }
  bool hold_low() const { return hold_low_; }
  bool hold_high() const { return hold_high_; }

  // Unload along the curve itself instead of the elastic line (see top).
  bool nonlinear_elastic() const { return nonlinear_elastic_; }
  void set_nonlinear_elastic(bool v) { nonlinear_elastic_ = v; }

  // The first u beyond u_from (side +1: u >= u_from, side -1: u <= u_from)
  // where side * F(u) >= target, walking along the curve. If the curve never
  // gets there, the point where side * F is largest (first one on a plateau).
  // Used by the hysteresis on a reversal, not per step; O(n), no allocation.
  struct Reach {
    double u;
    double f;  // Load(u)
    bool reached;
  };
  Reach FirstReach(double u_from, double target, int side) const;

 private:
  static Curve Build(std::vector<double> d, std::vector<double> f,
                     bool hold_low, bool hold_high, bool mirrored);
  double SlopeLow() const;
  double SlopeHigh() const;

  std::vector<double> d_;      // breakpoints, non-decreasing
  std::vector<double> f_;      // loads at d_
  std::vector<double> slope_;  // slope_[i] of segment [i, i+1] (0 if vertical)
  std::vector<double> area_;   // area_[i] = ∫_{d_0}^{d_i} F
  bool hold_low_ = false;
  bool hold_high_ = false;
  bool mirrored_ = false;
  bool nonlinear_elastic_ = false;
};

// --- Standard curves ----------------------------------------------------
Curve ElasticPlasticCurve(double k, double fy);
Curve BilinearCurve(double k, double fy, double k2);
Curve SofteningCurve(double k, double fy, double d_soft, double f_res);
Curve CrushPlateauCurve(double k, double f_plateau, double d_dense,
                        double k_dense);
Curve GapCurve(double gap, double k);
Curve TensionOnlyCurve(double k);
Curve CompressionOnlyCurve(double k);

using CurveParams = std::map<std::string, double, std::less<>>;

// "elastic_plastic", "bilinear", ... in the order of the list above.
std::vector<std::string> StandardCurveNames();
// Required parameter names of one standard curve (empty if unknown name).
std::vector<std::string> StandardCurveParamNames(std::string_view name);
// Problems with a name and its parameters; `where` is "/type" for an unknown
// name and "<base>/<name>" for a missing, unknown or bad parameter (pass
// base = "" if the parameters sit in the curve object itself).
std::vector<CurveIssue> ValidateStandardCurve(std::string_view name,
                                              const CurveParams& params,
                                              std::string_view base = "/params");
// Throws std::invalid_argument if ValidateStandardCurve finds problems.
Curve MakeStandardCurve(std::string_view name, const CurveParams& params);

// Segments whose slope exceeds the elastic stiffness k (KR > 1). Unloading
// along the elastic line from such a curve returns more energy than the
// loading put in, so the compiler should refuse or warn. `where` is
// "/points/<i>" (the segment's right-hand point index in the caller's table
// is not known here; i is the index in the built curve).
std::vector<CurveIssue> ValidateCurveStiffness(const Curve& curve, double k);

}  // namespace openkrash
