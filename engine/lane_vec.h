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

// The rotation matrix of a unit quaternion, Eigen's toRotationMatrix
// operation for operation (so it is the matrix Eigen gives).
template <class T>
OPENKRASH_LANE_INLINE M3<T> RotationMatrix(const Q4<T>& q) {
  const T tx = 2.0 * q.x, ty = 2.0 * q.y, tz = 2.0 * q.z;
  const T twx = tx * q.w, twy = ty * q.w, twz = tz * q.w;
  const T txx = tx * q.x, txy = ty * q.x, txz = tz * q.x;
  const T tyy = ty * q.y, tyz = tz * q.y, tzz = tz * q.z;
  return {{1.0 - (tyy + tzz), txy - twz, txz + twy,   //
           txy + twz, 1.0 - (txx + tzz), tyz - twx,   //
           txz - twy, tyz + twx, 1.0 - (txx + tyy)}};
}

// q / |q|: one division, then products.
template <class T>
OPENKRASH_LANE_INLINE Q4<T> Normalized(const Q4<T>& q) {
  const T inv = 1.0 / Sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {inv * q.w, inv * q.x, inv * q.y, inv * q.z};
}

// --- arrays of small vectors <-> lanes, by transposes ----------------------
// Four consecutive 3-vectors (12 doubles at p: x y z x y z ...) as lanes,
// and back, in three vector loads or stores and six two-register shuffles;
// four consecutive 4-vectors by a 4x4 transpose. Pure data movement: the
// values are those Gather and lane stores give. Worth it where a shuffle is
// one instruction (AVX-512VL's vpermt2pd); with AVX2 alone it is not.
OPENKRASH_LANE_INLINE D4 Load4(const double* p) {
  D4 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
OPENKRASH_LANE_INLINE void Store4(double* p, const D4& v) { __builtin_memcpy(p, &v, sizeof v); }

OPENKRASH_LANE_INLINE V3<D4> LoadAos3(const double* p) {
  const D4 a = Load4(p), b = Load4(p + 4), c = Load4(p + 8);
  // a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3
  const D4 tx = __builtin_shuffle(a, b, M4{0, 3, 6, 7});  // x0 x1 x2 .
  const D4 ty = __builtin_shuffle(a, b, M4{1, 4, 7, 0});  // y0 y1 y2 .
  const D4 tz = __builtin_shuffle(a, b, M4{2, 5, 0, 0});  // z0 z1 . .
  return {__builtin_shuffle(tx, c, M4{0, 1, 2, 5}), __builtin_shuffle(ty, c, M4{0, 1, 2, 6}),
          __builtin_shuffle(tz, c, M4{0, 1, 4, 7})};
}
OPENKRASH_LANE_INLINE void StoreAos3(double* p, const V3<D4>& v) {
  const D4 xy01 = __builtin_shuffle(v.x, v.y, M4{0, 4, 1, 5});  // x0 y0 x1 y1
  const D4 yz12 = __builtin_shuffle(v.y, v.z, M4{1, 5, 2, 6});  // y1 z1 y2 z2
  const D4 xy33 = __builtin_shuffle(v.x, v.y, M4{3, 7, 3, 7});  // x3 y3 x3 y3
  Store4(p, __builtin_shuffle(xy01, v.z, M4{0, 1, 4, 2}));      // x0 y0 z0 x1
  Store4(p + 4, __builtin_shuffle(yz12, v.x, M4{0, 1, 6, 2}));  // y1 z1 x2 y2
  Store4(p + 8, __builtin_shuffle(xy33, v.z, M4{6, 0, 1, 7}));  // z2 x3 y3 z3
}
OPENKRASH_LANE_INLINE void LoadAos4(const double* p, D4 (&c)[4]) {
  const D4 r0 = Load4(p), r1 = Load4(p + 4), r2 = Load4(p + 8), r3 = Load4(p + 12);
  const D4 t0 = __builtin_shuffle(r0, r1, M4{0, 4, 2, 6});
  const D4 t1 = __builtin_shuffle(r0, r1, M4{1, 5, 3, 7});
  const D4 t2 = __builtin_shuffle(r2, r3, M4{0, 4, 2, 6});
  const D4 t3 = __builtin_shuffle(r2, r3, M4{1, 5, 3, 7});
  c[0] = __builtin_shuffle(t0, t2, M4{0, 1, 4, 5});
  c[1] = __builtin_shuffle(t1, t3, M4{0, 1, 4, 5});
  c[2] = __builtin_shuffle(t0, t2, M4{2, 3, 6, 7});
  c[3] = __builtin_shuffle(t1, t3, M4{2, 3, 6, 7});
}
OPENKRASH_LANE_INLINE void StoreAos4(double* p, const D4 (&c)[4]) {
  const D4 t0 = __builtin_shuffle(c[0], c[1], M4{0, 4, 2, 6});
  const D4 t1 = __builtin_shuffle(c[0], c[1], M4{1, 5, 3, 7});
  const D4 t2 = __builtin_shuffle(c[2], c[3], M4{0, 4, 2, 6});
  const D4 t3 = __builtin_shuffle(c[2], c[3], M4{1, 5, 3, 7});
  Store4(p, __builtin_shuffle(t0, t2, M4{0, 1, 4, 5}));
  Store4(p + 4, __builtin_shuffle(t1, t3, M4{0, 1, 4, 5}));
  Store4(p + 8, __builtin_shuffle(t0, t2, M4{2, 3, 6, 7}));
  Store4(p + 12, __builtin_shuffle(t1, t3, M4{2, 3, 6, 7}));
}

}  // namespace openkrash::lanes

#pragma GCC diagnostic pop
