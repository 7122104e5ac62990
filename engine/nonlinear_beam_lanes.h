#pragma once
// The nonlinear-beam pass of ComputeBeamForces (beam.h), written once over
// a lane type T (simd/lanes.h) like the linear one (beam_lanes.h): a block
// of four nonlinear beams (Model::beam_nl_blocks) goes through the
// kernel's pose and load evaluation (beam_kernel.h) as D4 lanes, and only
// the update that branches on each beam's data (hysteresis, governors,
// hinges, rupture: nonlinear_beam.h) runs lane by lane in between. The
// same IEEE operations per lane either way, so the result equals the
// one-beam-at-a-time pass bit for bit. A block holding a beam that ruptured
// before this step runs its beams one at a time (T = double, through
// nonlinear_beam::OneLane): a ruptured beam's ends may be anywhere, and its
// lane would compute a pose of no use.
// simd/clones.cc instantiates it per instruction set (simd/kernels.h:
// nonlinear_beams). The plain statement of the physics is beam.cc's
// NonlinearUpdate and docs/beams.md.
#include "engine/beam_kernel.h"
#include "engine/beam_lanes.h"
#include "engine/model.h"
#include "engine/nonlinear_beam.h"
#include "engine/simd/beam_block_io.h"
#include "engine/simd/lanes.h"
#include "engine/state.h"
#include "engine/workspace.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace openkrash::beam_lanes {

// Lane l of the stiffness and damping fields of a LinearInput, out and in.
template <class T>
OPENKRASH_LANE_INLINE void LaneStiffness(const bk::LinearInput<T>& a, int l,
                                         bk::LinearInput<double>& out) {
  out.ka = lanes::At(a.ka, l);
  out.kt = lanes::At(a.kt, l);
  for (int k = 0; k < 3; ++k) out.ky[k] = lanes::At(a.ky[k], l), out.kz[k] = lanes::At(a.kz[k], l);
  for (int k = 0; k < 4; ++k) out.cd[k] = lanes::At(a.cd[k], l);
}
template <class T>
OPENKRASH_LANE_INLINE void SetLane(const bk::LinearInput<double>& v, int l, bk::LinearInput<T>& a) {
  lanes::At(a.ka, l) = v.ka;
  lanes::At(a.kt, l) = v.kt;
  for (int k = 0; k < 3; ++k) lanes::At(a.ky[k], l) = v.ky[k], lanes::At(a.kz[k], l) = v.kz[k];
  for (int k = 0; k < 4; ++k) lanes::At(a.cd[k], l) = v.cd[k];
  for (int k = 0; k < kBeamQ; ++k) lanes::At(a.q0[k], l) = v.q0[k], lanes::At(a.g0[k], l) = v.g0[k];
}

// The lanes [first, first + count) of nonlinear block k, all intact at the
// start of the step: four at once as D4, or one (count = 1) as double.
template <class T>
OPENKRASH_LANE_INLINE void NonlinearBlock(const Model& m, int k, int first, int count,
                                          const BodyStates& y, const Histories& h0, double dt,
                                          Histories& h1, Workspace& ws) {
  constexpr int W = lanes::Width<T>::value;
  const Model::BeamBlock& blk = m.beam_nl_blocks[k];
  bk::PoseInput<T> in;
  bk::LinearInput<T> li;
  GatherBlock(m, blk, first, y, ws, in, li);
  bk::Pose<T> p;
  bk::BeamPoseT(in, p);
  // Each lane's data-dependent update, on its own numbers.
  bool live[W];
  BeamVec q[W];
  for (int l = 0; l < W; ++l) {
    live[l] = false;
    if (l >= count) continue;
    bk::LinearInput<double> fixed, loads;
    LaneStiffness(li, l, fixed);
    for (int c = 0; c < kBeamQ; ++c) q[l][c] = lanes::At(p.q[c], l);
    live[l] = nonlinear_beam::UpdateLane(m, blk.beam[first + l], fixed, q[l], lanes::At(p.L, l),
                                         h0, h1, ws, loads);
    // A beam that ruptured now keeps its lane's constants (finite numbers;
    // its loads are not used).
    if (!live[l]) {
      loads = fixed;
      for (int c = 0; c < kBeamQ; ++c) loads.q0[c] = q[l][c], loads.g0[c] = 0;
    }
    SetLane(loads, l, li);
  }
  // Spare lanes of a partial block repeat the last beam's numbers.
  for (int l = count; l < W; ++l) {
    bk::LinearInput<double> v;
    LaneStiffness(li, count - 1, v);
    for (int c = 0; c < kBeamQ; ++c)
      v.q0[c] = lanes::At(li.q0[c], count - 1), v.g0[c] = lanes::At(li.g0[c], count - 1);
    SetLane(v, l, li);
  }
  bk::LinearLoads<T> out;
  bk::LinearLoadsT<T>(p, li, out);
  for (int l = 0; l < count; ++l) {
    if (!live[l]) continue;
    const int b = blk.beam[first + l];
    BeamVec g, gd;
    for (int c = 0; c < kBeamQ; ++c) g[c] = lanes::At(li.g0[c], l), gd[c] = lanes::At(out.gd[c], l);
    nonlinear_beam::BookLane(m, b, g, gd, lanes::At(p.L, l), lanes::At(out.P, l), dt, h0, h1, ws);
    AddNodeLoads(m, b, Get(out.F_j, l), Get(out.M_a, l), Get(out.M_b, l), ws);
  }
}

// The nonlinear beams, block by block in beam_nonlinear_ids order (model
// order), so the load sums run in the same order whichever way a block
// goes. Every evaluation, trial or committing, writes their histories.
template <class T>
OPENKRASH_LANE_INLINE void NonlinearBeamsPass(const Model& m, const BodyStates& y,
                                              const Histories& h0, double dt, Histories& h1,
                                              Workspace& ws) {
  constexpr int W = lanes::Width<T>::value;
  const int nblk = static_cast<int>(m.beam_nl_blocks.size());
  for (int k = 0; k < nblk; ++k) {
    const Model::BeamBlock& blk = m.beam_nl_blocks[k];
    bool batch = W > 1;
    for (int l = 0; l < blk.n; ++l) batch = batch && !h0.beams[4 * k + l].ruptured;
    if (batch) {
      NonlinearBlock<T>(m, k, 0, blk.n, y, h0, dt, h1, ws);
      continue;
    }
    for (int l = 0; l < blk.n; ++l)
      if (!nonlinear_beam::CarryRuptured(m, blk.beam[l], h0, h1, ws))
        nonlinear_beam::OneLane(m, k, l, y, h0, dt, h1, ws);
  }
}

}  // namespace openkrash::beam_lanes

#pragma GCC diagnostic pop
