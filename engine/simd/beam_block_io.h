#pragma once
// Lanes in and out of the beam kernel (engine/beam_kernel.h): reading a
// beam block's constants (Model::BeamBlock::c, fields BeamField in
// model.h, filled by PackBeamBlocks in beam.cc) as a D4 (all four lanes) or
// a double (lane l), and gathering the end masses' data into lanes. Data
// movement only; engine/beam_lanes.h is the pass that uses it.
#include <array>
#include <cstring>

#include "engine/beam_kernel.h"
#include "engine/model.h"
#include "engine/simd/lanes.h"
#include "engine/state.h"
#include "engine/workspace.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace openkrash::beam_lanes {

namespace bk = beam_kernel;

// Reads a block's constants: a D4 takes all four lanes, a double lane l.
// Per-lane data from elsewhere comes through lanes::Gather.
template <class T>
struct LaneIO;
template <>
struct LaneIO<double> {
  int l = 0;
  OPENKRASH_LANE_INLINE double Block(const std::array<double, 4>& a) const { return a[l]; }
  OPENKRASH_LANE_INLINE double Gather(const double* const* p, int o) const {
    return lanes::Gather<double>(p, o);
  }
  // Lane l of a four-lane history field (LinearBeamBlock).
  OPENKRASH_LANE_INLINE double Load(const double (&a)[4]) const { return a[l]; }
  OPENKRASH_LANE_INLINE void Store(double (&a)[4], double v) const { a[l] = v; }
};
template <>
struct LaneIO<lanes::D4> {
  OPENKRASH_LANE_INLINE lanes::D4 Block(const std::array<double, 4>& a) const {
    lanes::D4 v;
    std::memcpy(&v, a.data(), sizeof v);
    return v;
  }
  OPENKRASH_LANE_INLINE lanes::D4 Gather(const double* const* p, int o) const {
    return lanes::Gather<lanes::D4>(p, o);
  }
  OPENKRASH_LANE_INLINE lanes::D4 Load(const double (&a)[4]) const {
    lanes::D4 v;
    std::memcpy(&v, a, sizeof v);
    return v;
  }
  OPENKRASH_LANE_INLINE void Store(double (&a)[4], const lanes::D4& v) const {
    std::memcpy(a, &v, sizeof v);
  }
};

template <class T>
OPENKRASH_LANE_INLINE Vec3 Get(const bk::V3<T>& v, int l) {
  return Vec3(lanes::At(v.x, l), lanes::At(v.y, l), lanes::At(v.z, l));
}

// Per lane: pointers to the data of the lane's beam ends (mass a = end i).
template <int W>
struct EndPointers {
  const double *p_a[W], *p_b[W], *v_a[W], *v_b[W], *w_a[W], *w_b[W], *q_a[W], *q_b[W];
};

template <int W>
OPENKRASH_LANE_INLINE void PointEnds(const Model& m, const BodyStates& y, const Workspace& ws,
                                     int l, int b, EndPointers<W>& e) {
  const int ma = m.beam_mass_i[b], mb = m.beam_mass_j[b];
  e.p_a[l] = y.p_W[ma].data(), e.p_b[l] = y.p_W[mb].data();
  e.v_a[l] = y.v_W[ma].data(), e.v_b[l] = y.v_W[mb].data();
  e.w_a[l] = ws.w_W[ma].data(), e.w_b[l] = ws.w_W[mb].data();
  e.q_a[l] = y.q_WB[ma].coeffs().data(), e.q_b[l] = y.q_WB[mb].coeffs().data();  // x y z w
}

template <class T, int W>
OPENKRASH_LANE_INLINE void GatherEnds(const LaneIO<T>& io, const EndPointers<W>& e,
                                      bk::PoseInput<T>& in) {
  auto v3 = [&](const double* const* p) { return bk::V3<T>{io.Gather(p, 0), io.Gather(p, 1), io.Gather(p, 2)}; };
  auto q4 = [&](const double* const* p) {
    return bk::Q4<T>{io.Gather(p, 3), io.Gather(p, 0), io.Gather(p, 1), io.Gather(p, 2)};
  };
  in.p_a = v3(e.p_a), in.p_b = v3(e.p_b);
  in.v_a = v3(e.v_a), in.v_b = v3(e.v_b);
  in.w_a = v3(e.w_a), in.w_b = v3(e.w_b);
  in.q_a = q4(e.q_a), in.q_b = q4(e.q_b);
  // The rotation matrices from the attitudes in registers, as the rotation
  // pass computed ws.R_WB (lane_vec.h RotationMatrix: the same bits), which
  // is cheaper than gathering their 18 elements.
  in.R_a = lanes::RotationMatrix(in.q_a);
  in.R_b = lanes::RotationMatrix(in.q_b);
}

// The beam's own constants from its block.
template <class T>
OPENKRASH_LANE_INLINE void BlockConstants(const LaneIO<T>& io, const Model::BeamBlock& blk,
                                          bk::PoseInput<T>& in, bk::LinearInput<T>& li) {
  const auto& c = blk.c;
  auto v3 = [&](int f) { return bk::V3<T>{io.Block(c[f]), io.Block(c[f + 1]), io.Block(c[f + 2])}; };
  auto q4 = [&](int f) {
    return bk::Q4<T>{io.Block(c[f]), io.Block(c[f + 1]), io.Block(c[f + 2]), io.Block(c[f + 3])};
  };
  in.r_iB = v3(kBlockRi), in.r_jB = v3(kBlockRj);
  in.q_iE0 = q4(kBlockQi), in.q_jE0 = q4(kBlockQj);
  in.L0 = io.Block(c[kBlockL0]);
  li.ka = io.Block(c[kBlockKa]);
  li.kt = io.Block(c[kBlockKt]);
  for (int k = 0; k < 3; ++k) li.ky[k] = io.Block(c[kBlockKy + k]), li.kz[k] = io.Block(c[kBlockKz + k]);
  for (int k = 0; k < 4; ++k) li.cd[k] = io.Block(c[kBlockCd + k]);
}

// Lanes [first, first + W) of block blk (W = 4 for D4, 1 for double): the
// end masses' data and the beams' constants into the kernel's inputs. The
// returned LaneIO reads and writes the block's per-lane histories.
template <class T>
OPENKRASH_LANE_INLINE LaneIO<T> GatherBlock(const Model& m, const Model::BeamBlock& blk, int first,
                                            const BodyStates& y, const Workspace& ws,
                                            bk::PoseInput<T>& in, bk::LinearInput<T>& li) {
  constexpr int W = lanes::Width<T>::value;
  LaneIO<T> io;
  if constexpr (W == 1) io.l = first;
  EndPointers<W> ends;
  for (int l = 0; l < W; ++l) PointEnds(m, y, ws, l, blk.beam[first + l], ends);
  GatherEnds(io, ends, in);
  BlockConstants(io, blk, in, li);
  return io;
}

}  // namespace openkrash::beam_lanes

#pragma GCC diagnostic pop
