#pragma once
// Small rotation helpers on top of Eigen. Frames follow Drake's monogram
// notation: q_WB is the attitude of body B in the ground (world) frame W,
// w_B the angular velocity of B expressed in B.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace openkrash {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// Rotation vector (axis * angle) of a unit quaternion, angle in [0, pi].
inline Vec3 QuatLog(const Quat& q_in) {
  Quat q = q_in;
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double s2 = v.squaredNorm();
  const double w = q.w();
  // Small angles (the common case: beam ends turn little relative to their
  // chord): atan(x)/x = 1 - x²/3 + x⁴/5 - x⁶/7 + x⁸/9 - ..., x = s/w; for
  // x < 0.05 the first omitted term is below 1e-14, so this matches
  // atan2 to round-off at a fraction of its cost.
  // One division (1/w, which does not wait for s2), not two in a row: the
  // beam kernel's critical path runs through here.
  if (s2 < 0.0025 * w * w) {
    const double iw = 1.0 / w;
    const double x2 = s2 * (iw * iw);
    const double f = 1.0 - x2 * (1.0 / 3 - x2 * (1.0 / 5 - x2 * (1.0 / 7 - x2 * (1.0 / 9))));
    return (2.0 * f * iw) * v;
  }
  const double s = std::sqrt(s2);
  return (2.0 * std::atan2(s, w) / s) * v;
}

// Unit quaternion of a rotation vector.
inline Quat QuatExp(const Vec3& r) {
  const double a = r.norm();
  if (a < 1e-12) {
    Quat q(1.0, 0.5 * r.x(), 0.5 * r.y(), 0.5 * r.z());
    q.normalize();
    return q;
  }
  const double s = std::sin(0.5 * a) / a;
  return Quat(std::cos(0.5 * a), s * r.x(), s * r.y(), s * r.z());
}

// Attitude from roll, pitch, yaw (3-2-1 sequence: yaw about z, then pitch
// about the new y, then roll about the new x), radians.
inline Quat QuatFromEuler321(double roll, double pitch, double yaw) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) *
         Quat(Eigen::AngleAxisd(pitch, Vec3::UnitY())) *
         Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()));
}

// Roll, pitch, yaw (radians) of an attitude; pitch in [-pi/2, pi/2]. Near
// pitch = ±90° the split between roll and yaw is arbitrary (gimbal lock is
// only in the report; the state is a quaternion).
inline Vec3 Euler321FromQuat(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  const double sp = std::clamp(-R(2, 0), -1.0, 1.0);
  const double pitch = std::asin(sp);
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Vec3(roll, pitch, yaw);
}

// Quaternion time derivative for body-frame angular velocity w_B.
inline Eigen::Vector4d QuatDot(const Quat& q, const Vec3& w_B) {
  const Quat dq = q * Quat(0.0, w_B.x(), w_B.y(), w_B.z());
  return 0.5 * dq.coeffs();
}

// The smallest rotation that turns unit vector a into unit vector b.
inline Quat ShortestArc(const Vec3& a, const Vec3& b) {
  const double c = a.dot(b);
  if (c < -1.0 + 1e-12) {
    Vec3 axis = a.cross(Vec3::UnitX());
    if (axis.squaredNorm() < 1e-12) axis = a.cross(Vec3::UnitY());
    axis.normalize();
    return Quat(0.0, axis.x(), axis.y(), axis.z());
  }
  const Vec3 v = a.cross(b);
  Quat q(1.0 + c, v.x(), v.y(), v.z());
  q.normalize();
  return q;
}

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;

}  // namespace openkrash
