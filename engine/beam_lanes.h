#pragma once
// The linear-beam pass of ComputeBeamForces (beam.h), written once over a
// lane type T (simd/lanes.h): a block of four linear beams through the
// kernel (beam_kernel.h) as D4 lanes, or one beam as double, with the same
// IEEE operations either way, then the histories, energies, peaks and node
// loads. simd/clones.cc instantiates it per instruction set
// (simd/kernels.h: linear_beams); the nonlinear beams (beam.cc) use its
// scalar pieces. The plain statement of the beam is in
// engine/reference/reference_step.cc.
#include "engine/beam_kernel.h"
#include "engine/model.h"
#include "engine/simd/beam_block_io.h"
#include "engine/simd/lanes.h"
#include "engine/state.h"
#include "engine/workspace.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace openkrash::beam_lanes {

// The peaks after a committed evaluation with total generalised force gt
// (elastic + damping): largest |axial load| and squared end bending moment.
// One formula for the batch (T = D4) and for one beam (T = double).
template <class T>
OPENKRASH_LANE_INLINE void BookPeaks(const T* gt, const T& axial0, const T& moment2_0, T& axial,
                                     T& moment2) {
  axial = lanes::Max(axial0, lanes::Abs(gt[0]));
  const T mi2 = gt[2] * gt[2] + gt[3] * gt[3], mj2 = gt[5] * gt[5] + gt[6] * gt[6];
  moment2 = lanes::Max(moment2_0, lanes::Max(mi2, mj2));
}

// Node loads into the mass totals.
inline void AddNodeLoads(const Model& m, int b, const Vec3& F_j, const Vec3& M_a, const Vec3& M_b,
                         Workspace& ws) {
  const int ma = m.beam_mass_i[b], mb = m.beam_mass_j[b];
  ws.force_W[mb] += F_j;
  ws.force_W[ma] -= F_j;
  ws.torque_W[mb] += M_b;
  ws.torque_W[ma] += M_a;
}

// The lanes [first, first + count) of block k of linear beams through the
// kernel: all four at once as D4, or one (count = 1) as double.
template <class T>
OPENKRASH_LANE_INLINE void LinearBlock(const Model& m, int k, int first, int count,
                                       const BodyStates& y, const LinearBeamBlock& s0, double dt,
                                       LinearBeamBlock& s1, Workspace& ws, bool commit) {
  const Model::BeamBlock& blk = m.beam_blocks[k];
  bk::PoseInput<T> in;
  bk::LinearInput<T> li;
  const LaneIO<T> io = GatherBlock(m, blk, first, y, ws, in, li);
  for (int c = 0; c < kBeamQ; ++c) li.q0[c] = io.Load(s0.q[c]), li.g0[c] = io.Load(s0.g[c]);
  bk::Pose<T> p;
  bk::BeamPoseT(in, p);
  bk::LinearLoads<T> out;
  bk::LinearLoadsT<T>(p, li, out);
  // A trial evaluation's histories are thrown away (the integrator
  // evaluates again at the state it commits), so only a committing one
  // books the state the next step starts from, energies and outputs. One
  // copy of this code serves both (a runtime flag, not a template).
  if (commit) {
    for (int c = 0; c < kBeamQ; ++c) io.Store(s1.q[c], p.q[c]), io.Store(s1.g[c], out.g[c]);
    io.Store(s1.strain_work, io.Load(s0.strain_work) + out.dW);
    io.Store(s1.damping_work,
             io.Load(s0.damping_work) + 0.5 * (io.Load(s0.damping_power) + out.P) * dt);
    io.Store(s1.damping_power, out.P);
    // Peaks of the total loads, as NonlinearBeam books them.
    T gt[kBeamQ];
    for (int c = 0; c < kBeamQ; ++c) gt[c] = out.g[c] + out.gd[c];
    T axial, moment2;
    BookPeaks(gt, io.Load(s0.peak_axial), io.Load(s0.peak_moment2), axial, moment2);
    io.Store(s1.peak_axial, axial);
    io.Store(s1.peak_moment2, moment2);
    if (ws.record_beam_outputs) {
      for (int l = 0; l < count; ++l) {
        const int b = blk.beam[first + l];
        for (int c = 0; c < kBeamQ; ++c) ws.beam_g_total[b][c] = lanes::At(gt[c], l);
        ws.beam_length[b] = lanes::At(p.L, l);
      }
    }
  }
  for (int l = 0; l < count; ++l)
    AddNodeLoads(m, blk.beam[first + l], Get(out.F_j, l), Get(out.M_a, l), Get(out.M_b, l), ws);
}


// The linear beams, block by block in model order: four lanes at once as
// D4, or (T = double) one beam at a time, every lane (a part block's spare
// lanes too, so the histories match a batch's). The order of the load sums
// is fixed by the model, so results do not depend on the CPU or on how the
// blocks are run.
template <class T>
OPENKRASH_LANE_INLINE void LinearBeamsPass(const Model& m, const BodyStates& y, const Histories& h0,
                                           double dt, Histories& h1, Workspace& ws, bool commit) {
  const int nblk = static_cast<int>(m.beam_blocks.size());
  for (int k = 0; k < nblk; ++k) {
    const LinearBeamBlock& s0 = h0.linear[k];
    LinearBeamBlock& s1 = h1.linear[k];
    if constexpr (lanes::Width<T>::value == 1) {
      for (int l = 0; l < 4; ++l)
        LinearBlock<T>(m, k, l, l < m.beam_blocks[k].n ? 1 : 0, y, s0, dt, s1, ws, commit);
    } else {
      LinearBlock<T>(m, k, 0, m.beam_blocks[k].n, y, s0, dt, s1, ws, commit);
    }
  }
}

}  // namespace openkrash::beam_lanes

#pragma GCC diagnostic pop
