#pragma once
// Small vectors, 3x3 matrices and quaternions over a lane type T (lanes.h):
// the arithmetic of the batched kernels (beam_kernel.h, the KRASH
// predictor and corrector in integrator.cc), written out so it inlines
// into their loops. Quaternions are (w, x, y, z); matrices row-major.
#include "engine/lanes.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace openkrash::lanes {

template <class T>
struct V3 {
  T x, y, z;
};
template <class T>
OPENKRASH_LANE_INLINE V3<T> operator+(const V3<T>& a, const V3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
OPENKRASH_LANE_INLINE V3<T> operator-(const V3<T>& a, const V3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
OPENKRASH_LANE_INLINE V3<T> operator-(const V3<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
OPENKRASH_LANE_INLINE V3<T> Scale(const T& s, const V3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
OPENKRASH_LANE_INLINE T Dot(const V3<T>& a, const V3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
OPENKRASH_LANE_INLINE V3<T> Cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Row-major 3×3.
template <class T>
struct M3 {
  T m[9];
};
template <class T>
OPENKRASH_LANE_INLINE V3<T> Mul(const M3<T>& R, const V3<T>& v) {
  return {R.m[0] * v.x + R.m[1] * v.y + R.m[2] * v.z, R.m[3] * v.x + R.m[4] * v.y + R.m[5] * v.z,
          R.m[6] * v.x + R.m[7] * v.y + R.m[8] * v.z};
}
template <class T>
OPENKRASH_LANE_INLINE V3<T> MulT(const M3<T>& R, const V3<T>& v) {
  return {R.m[0] * v.x + R.m[3] * v.y + R.m[6] * v.z, R.m[1] * v.x + R.m[4] * v.y + R.m[7] * v.z,
          R.m[2] * v.x + R.m[5] * v.y + R.m[8] * v.z};
}

template <class T>
struct Q4 {
  T w, x, y, z;
};
template <class T>
OPENKRASH_LANE_INLINE Q4<T> Mul(const Q4<T>& a, const Q4<T>& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
// conj(a) · b: b seen from frame a.
template <class T>
OPENKRASH_LANE_INLINE Q4<T> ConjMul(const Q4<T>& a, const Q4<T>& b) {
  return {a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z,
          a.w * b.x - a.x * b.w - a.y * b.z + a.z * b.y,
          a.w * b.y + a.x * b.z - a.y * b.w - a.z * b.x,
          a.w * b.z - a.x * b.y + a.y * b.x - a.z * b.w};
}

// q / |q|: one division, then products.
template <class T>
OPENKRASH_LANE_INLINE Q4<T> Normalized(const Q4<T>& q) {
  const T inv = 1.0 / Sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {inv * q.w, inv * q.x, inv * q.y, inv * q.z};
}

}  // namespace openkrash::lanes

#pragma GCC diagnostic pop
