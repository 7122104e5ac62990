#include "engine/volume.h"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace openkrash {
namespace {

using Eigen::Vector3d;
using Kind = VolumeShape::Kind;

std::vector<Vector3d> UnitCube() {
  return {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
}

// x -> R (S x) + t, with S a shear (det 1) and R a rotation.
std::vector<Vector3d> Transform(const std::vector<Vector3d>& pts,
                                const Eigen::Matrix3d& m, const Vector3d& t) {
  std::vector<Vector3d> out;
  for (const Vector3d& p : pts) out.push_back(m * p + t);
  return out;
}

Eigen::Matrix3d SomeRotation() {
  return (Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()) *
          Eigen::AngleAxisd(-1.9, Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d SomeShear() {
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  s(0, 1) = 0.4;
  s(0, 2) = -0.3;
  s(1, 2) = 0.8;
  return s;
}

}  // namespace

TEST_CASE("the unit cube has volume 1 and its centre lies 0.5 inside",
          "[volume]") {
  const auto c = UnitCube();
  REQUIRE(ClassifyCorners(c) == Kind::kHexahedron);
  CHECK(ComputeVolume(Kind::kHexahedron, c) == Approx(1.0).epsilon(1e-14));
  CHECK(PenetrationDepth(Kind::kHexahedron, c, {0.5, 0.5, 0.5}) ==
        Approx(0.5).epsilon(1e-14));
  CHECK(PenetrationDepth(Kind::kHexahedron, c, {0.5, 0.5, 0.9}) ==
        Approx(0.1).epsilon(1e-12));
  CHECK(PenetrationDepth(Kind::kHexahedron, c, {0.2, 0.7, 0.35}) ==
        Approx(0.2).epsilon(1e-12));
  CHECK(PenetrationDepth(Kind::kHexahedron, c, {1.5, 0.5, 0.5}) == 0.0);
  CHECK(PenetrationDepth(Kind::kHexahedron, c, {-0.01, 0.5, 0.5}) == 0.0);
}

TEST_CASE("a translated, rotated and sheared hexahedron keeps its volume, and "
          "a scaled one scales by the determinant",
          "[volume]") {
  const auto cube = UnitCube();
  const Vector3d t(12.0, -3.5, 40.0);
  const Eigen::Matrix3d r = SomeRotation(), s = SomeShear();
  const auto moved = Transform(cube, r * s, t);
  REQUIRE(ClassifyCorners(moved) == Kind::kHexahedron);
  // Round-off only: 1e-12 relative for coordinates ~40.
  CHECK(ComputeVolume(Kind::kHexahedron, moved) == Approx(1.0).epsilon(1e-12));
  Eigen::Matrix3d scale = Eigen::Vector3d(2.0, 3.0, 0.5).asDiagonal();
  const auto scaled = Transform(cube, r * scale, t);
  CHECK(ComputeVolume(Kind::kHexahedron, scaled) == Approx(3.0).epsilon(1e-12));
  // The centre of the rotated (unsheared) cube stays 0.5 deep.
  const auto rotated = Transform(cube, r, t);
  CHECK(PenetrationDepth(Kind::kHexahedron, rotated,
                         r * Vector3d(0.5, 0.5, 0.5) + t) ==
        Approx(0.5).epsilon(1e-12));
  // Mirrored numbering: same volume, negative signed volume.
  auto mirrored = cube;
  for (auto& p : mirrored) p.x() = -p.x();
  CHECK(HexahedronSignedVolume(mirrored.data()) == Approx(-1.0));
  CHECK(ComputeVolume(Kind::kHexahedron, mirrored) == Approx(1.0));
}

TEST_CASE("a trapezoidal prism has volume (a + b)/2 h L, and a hexahedron "
          "with a warped top face the bilinear average height",
          "[volume]") {
  // Trapezoid in x-y (a = 2 at y = 0, b = 1 at y = 1.5), extruded L = 3 in z.
  const double a = 2.0, b = 1.0, h = 1.5, len = 3.0;
  std::vector<Vector3d> prism = {
      {0, 0, 0},   {a, 0, 0},   {0.5 + b, h, 0},   {0.5, h, 0},
      {0, 0, len}, {a, 0, len}, {0.5 + b, h, len}, {0.5, h, len}};
  CHECK(ComputeVolume(ClassifyCorners(prism), prism) ==
        Approx((a + b) / 2 * h * len).epsilon(1e-14));
  // Its hull is the same solid (planar faces, convex).
  CHECK(ComputeVolume(Kind::kHull, prism) ==
        Approx((a + b) / 2 * h * len).epsilon(1e-12));
  // Unit square base, top corners at heights 1, 2, 3, 4: the top face is a
  // twisted bilinear patch; V = int int h(u,v) du dv = mean height 2.5
  // exactly for the trilinear hexahedron (the hull would differ).
  std::vector<Vector3d> warped = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                  {0, 0, 1}, {1, 0, 2}, {1, 1, 3}, {0, 1, 4}};
  CHECK(ComputeVolume(Kind::kHexahedron, warped) == Approx(2.5).epsilon(1e-14));
  // The same solid rotated and sheared.
  const auto moved = Transform(warped, SomeRotation() * SomeShear(),
                               Vector3d(1, 2, 3));
  CHECK(ComputeVolume(Kind::kHexahedron, moved) == Approx(2.5).epsilon(1e-12));
}

TEST_CASE("a planar outline's 'volume' is its area, in any orientation, and "
          "penetration is measured in its plane",
          "[volume]") {
  // L-shaped (non-convex) outline: 2 x 2 square minus a 1 x 1 corner.
  std::vector<Vector3d> ell = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0},
                               {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  REQUIRE(ClassifyCorners(ell) == Kind::kPolygon);
  CHECK(ComputeVolume(Kind::kPolygon, ell) == Approx(3.0).epsilon(1e-14));
  // (0.5, 0.5) is 0.5 from its nearest edges, x = 0 and y = 0.
  CHECK(PenetrationDepth(Kind::kPolygon, ell, {0.5, 0.5, 0.0}) ==
        Approx(0.5).epsilon(1e-14));
  // In the notch: outside.
  CHECK(PenetrationDepth(Kind::kPolygon, ell, {1.5, 1.5, 0.0}) == 0.0);
  // Off the plane: projected first.
  CHECK(PenetrationDepth(Kind::kPolygon, ell, {0.5, 1.8, 7.0}) ==
        Approx(0.2).epsilon(1e-12));
  // Rotated into a general plane and reversed: same area and depth.
  const Eigen::Matrix3d r = SomeRotation();
  const Vector3d t(5, 6, 7);
  std::vector<Vector3d> tilted;
  for (auto it = ell.rbegin(); it != ell.rend(); ++it) tilted.push_back(r * *it + t);
  REQUIRE(ClassifyCorners(tilted) == Kind::kPolygon);
  CHECK(ComputeVolume(Kind::kPolygon, tilted) == Approx(3.0).epsilon(1e-12));
  CHECK(PenetrationDepth(Kind::kPolygon, tilted, r * Vector3d(0.5, 0.5, 0) + t) ==
        Approx(0.5).epsilon(1e-12));
  // A triangle (3 corners) and 8 coplanar corners are outlines too.
  std::vector<Vector3d> tri = {{0, 0, 0}, {4, 0, 0}, {0, 3, 0}};
  CHECK(ClassifyCorners(tri) == Kind::kPolygon);
  CHECK(ComputeVolume(Kind::kPolygon, tri) == Approx(6.0));
  std::vector<Vector3d> oct;
  for (int k = 0; k < 8; ++k) {
    const double phi = 2 * std::numbers::pi * k / 8;
    oct.push_back({0.0, std::cos(phi), std::sin(phi)});
  }
  CHECK(ClassifyCorners(oct) == Kind::kPolygon);
  CHECK(ComputeVolume(Kind::kPolygon, oct) ==
        Approx(2 * std::sqrt(2.0)).epsilon(1e-14));  // (n/2) sin(2 pi/n)
}

TEST_CASE("the convex hull of the cube's corners plus interior, face and "
          "edge points has volume 1",
          "[volume]") {
  std::vector<Vector3d> pts = UnitCube();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (int i = 0; i < 40; ++i) pts.push_back({u(rng), u(rng), u(rng)});
  // Points exactly on faces and edges (coplanar/collinear with hull parts)
  // put first, so they are seen before the corners that hide them.
  std::vector<Vector3d> all = {{0.5, 0.5, 0}, {0.5, 0, 0}, {1, 0.5, 1},
                               {0, 0.3, 0.6}, {1, 1, 0.5}, {0.25, 1, 1}};
  all.insert(all.end(), pts.begin(), pts.end());
  REQUIRE(ClassifyCorners(all) == Kind::kHull);
  CHECK(ComputeVolume(Kind::kHull, all) == Approx(1.0).epsilon(1e-12));
  CHECK(PenetrationDepth(Kind::kHull, all, {0.5, 0.5, 0.5}) ==
        Approx(0.5).epsilon(1e-12));
  CHECK(PenetrationDepth(Kind::kHull, all, {0.9, 0.5, 0.5}) ==
        Approx(0.1).epsilon(1e-12));
  CHECK(PenetrationDepth(Kind::kHull, all, {0.5, 1.2, 0.5}) == 0.0);
  // Transformed cloud: volume det(R S) = 1.
  const auto moved = Transform(all, SomeRotation() * SomeShear(), {3, 2, 1});
  CHECK(ComputeVolume(Kind::kHull, moved) == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("the hull of n points on a sphere is a closed triangulation whose "
          "volume deficit from 4/3 pi falls as 1/n, and four corners give the "
          "tetrahedron",
          "[volume]") {
  // Fibonacci sphere: every point is a hull vertex, so F = 2 n - 4 (Euler),
  // and the inscribed polyhedron misses caps of total volume ~ c/n.
  auto sphere = [](int n) {
    std::vector<Vector3d> p;
    const double ga = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
      p.push_back({r * std::cos(ga * i), r * std::sin(ga * i), z});
    }
    return p;
  };
  const double ball = 4.0 / 3.0 * std::numbers::pi;
  double deficit[2];
  const int ns[2] = {100, 200};
  for (int k = 0; k < 2; ++k) {
    const auto pts = sphere(ns[k]);
    ConvexHull hull;
    BuildConvexHull(pts, hull);
    CHECK(hull.faces.size() == static_cast<size_t>(2 * ns[k] - 4));
    // Every input point inside or on the hull (to round-off).
    double worst = -1.0;
    for (const auto& q : pts) {
      for (size_t f = 0; f < hull.faces.size(); ++f) {
        worst = std::max(worst, hull.normal[f].dot(q) - hull.offset[f]);
      }
    }
    CHECK(worst < 1e-12);
    deficit[k] = ball - ConvexHullVolume(pts, hull);
    CHECK(deficit[k] > 0.0);
  }
  CHECK(deficit[0] < 0.06 * ball);
  CHECK(deficit[1] / deficit[0] == Approx(0.5).margin(0.05));
  std::vector<Vector3d> tet = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  REQUIRE(ClassifyCorners(tet) == Kind::kHull);
  CHECK(ComputeVolume(Kind::kHull, tet) == Approx(1.0 / 6.0).epsilon(1e-14));
}

TEST_CASE("a dented (non-convex) hexahedron: points in the dent are outside",
          "[volume]") {
  // Corner 6 pushed in towards the centre: the solid is non-convex there.
  auto c = UnitCube();
  c[6] = {0.4, 0.4, 0.4};
  // A point near the original corner is no longer inside.
  CHECK(PenetrationDepth(Kind::kHexahedron, c, {0.9, 0.9, 0.9}) == 0.0);
  // One near the opposite corner still is.
  CHECK(PenetrationDepth(Kind::kHexahedron, c, {0.1, 0.1, 0.1}) ==
        Approx(0.1).epsilon(1e-9));
  CHECK(ComputeVolume(Kind::kHexahedron, c) < 1.0);
  CHECK(ComputeVolume(Kind::kHexahedron, c) > 0.0);
}

TEST_CASE("occupiable volumes reject too few or collinear corners",
          "[volume]") {
  std::vector<Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  CHECK_THROWS_AS(ClassifyCorners(two), std::invalid_argument);
  std::vector<Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  CHECK_THROWS_AS(ClassifyCorners(line), std::invalid_argument);
  CHECK_THROWS_AS(ComputeVolume(Kind::kHexahedron, line),
                  std::invalid_argument);
}

}  // namespace openkrash
