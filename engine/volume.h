#pragma once
// Occupiable volumes (docs/method.md, "Auxiliary results"): the volume of a
// cabin region given by
// corner nodes, and the depth by which a point (a mass) has entered it.
//
// Three kinds, chosen from the corners by ClassifyCorners():
//
//   kPolygon    all corners in one plane (within 1e-6 of the bounding-box
//               diagonal by default), e.g. a fuselage SECTION model's cabin
//               outline. The corners are a simple polygon in the given order
//               (either sense). Its "volume" is its area, m^2 (per unit
//               length of the section); the caller reports it as m^2.
//               Area = |1/2 sum p_i x p_{i+1}| (Newell), exact for a planar
//               polygon wherever it lies in space.
//   kHexahedron exactly 8 corners, not coplanar, in the usual FE numbering:
//               0-1-2-3 the bottom face, counter-clockwise seen from the top
//               (from node 4's side), 4-7 the top face with node i+4 above
//               node i. The volume is that of the trilinear hexahedron
//                 x(u,v,w) = sum_i N_i(u,v,w) x_i,  (u,v,w) in [0,1]^3,
//               V = int det J. det J is at most quadratic in each of u, v, w
//               (each column of J is constant in its own variable and linear
//               in the other two), so 2x2x2 Gauss quadrature integrates it
//               exactly: the result is exact for moved, sheared and twisted
//               hexahedra with non-planar faces (the quantity Grandy 1997,
//               "Efficient computation of volume of hexahedral cells",
//               evaluates with triple products). The absolute value is
//               returned (an
//               element numbered mirror-wise gives the same volume).
//   kHull       anything else with >= 4 corners not all coplanar: the convex
//               hull of the points (incremental 3-D hull, O(n^2), fine for n
//               up to a few hundred). Volume = sum over the hull triangles of
//               the tetrahedra they form with an interior point.
//
// Penetration depth: the distance from p to the nearest boundary when p is
// inside, 0 when outside.
//   kPolygon     p is first projected onto the polygon's plane; inside by
//                winding number in the plane; depth = distance to the
//                nearest edge.
//   kHexahedron  the boundary is each face split into 4 triangles about the
//                face centroid (24 triangles, watertight; exact for planar
//                faces, a close approximation of a twisted bilinear face);
//                inside by the generalised winding number (solid angles),
//                so a dented, non-convex hexahedron works too; depth =
//                distance to the nearest triangle.
//   kHull        inside when on the inner side of every face plane; depth =
//                smallest distance to a face plane (exact for a convex body).
//
// Allocation: the polygon and hexahedron paths allocate nothing and may be
// called every output step. The hull path builds a ConvexHull, which
// allocates; to query many points per step build it once with
// BuildConvexHull() (reusing a ConvexHull keeps its capacity).
#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <vector>

namespace openkrash {

struct VolumeShape {
  enum class Kind { kPolygon, kHexahedron, kHull };
};

// Throws std::invalid_argument for fewer than 3 corners or all corners
// (nearly) on one line. rel_tol is relative to the bounding-box diagonal.
VolumeShape::Kind ClassifyCorners(const std::vector<Eigen::Vector3d>& corners,
                                  double rel_tol = 1e-6);

// Volume (m^3) or, for kPolygon, area (m^2). Throws std::invalid_argument
// when the corner count does not fit the kind.
double ComputeVolume(VolumeShape::Kind kind,
                     const std::vector<Eigen::Vector3d>& corners);
double PenetrationDepth(VolumeShape::Kind kind,
                        const std::vector<Eigen::Vector3d>& corners,
                        const Eigen::Vector3d& p);

// The pieces, for callers that know the kind.
double PolygonArea(const Eigen::Vector3d* corners, size_t n);
double PolygonPenetrationDepth(const Eigen::Vector3d* corners, size_t n,
                               const Eigen::Vector3d& p);
// Signed: > 0 for the numbering above, < 0 for a mirrored or inverted one.
double HexahedronSignedVolume(const Eigen::Vector3d* c);
double HexahedronPenetrationDepth(const Eigen::Vector3d* c,
                                  const Eigen::Vector3d& p);

struct ConvexHull {
  std::vector<std::array<int, 3>> faces;  // vertex indices, outward CCW
  std::vector<Eigen::Vector3d> normal;    // unit outward normal per face
  std::vector<double> offset;             // normal . x = offset on the face
  Eigen::Vector3d interior = Eigen::Vector3d::Zero();  // a point inside
};
// Throws std::invalid_argument when the points span no volume.
void BuildConvexHull(const std::vector<Eigen::Vector3d>& points,
                     ConvexHull& hull);
double ConvexHullVolume(const std::vector<Eigen::Vector3d>& points,
                        const ConvexHull& hull);
double ConvexHullPenetrationDepth(const ConvexHull& hull,
                                  const Eigen::Vector3d& p);

}  // namespace openkrash
