#pragma once
// The per-lane pieces of the nonlinear-beam pass (nonlinear_beam_lanes.h),
// in beam.cc: what is data-dependent per beam (the Figure-6 hysteresis of
// each direction with a curve, the coupled-block governors, plastic
// hinges, rupture) runs here on one lane's numbers; where the beam is and
// what its loads do to the masses run in lanes around it. Baseline code,
// called from every instruction set's clone of the pass (simd/clones.cc).
#include "engine/beam_kernel.h"
#include "engine/model.h"
#include "engine/state.h"
#include "engine/workspace.h"

namespace openkrash::nonlinear_beam {

// A beam ruptured before this step carries nothing: its histories stay,
// its loads are zero (returns true). false: it is intact.
bool CarryRuptured(const Model& model, int beam, const Histories& base, Histories& next,
                   Workspace& ws);

// The step of an intact beam at its new pose (q, L): the hysteresis of its
// directions, governors, hinges (writes next.beams_nl, ws.beam_kr, perm
// set, branch), then the rupture checks. `fixed` is the beam's stiffness
// and damping from its block (ka, kt, the bending blocks condensed for the
// end fixity, cd). Returns false when the beam ruptured now (its histories
// and outputs are written; it carries nothing). Otherwise books q, g and
// the strain work in `next` and fills `loads`
// for the kernel's load evaluation (LinearLoadsT): the tangent bending
// blocks, the damping coefficients (scaled by KR when the beam says so),
// and the known elastic force as g0 with q0 = q, so the kernel adds no
// increment of its own.
bool UpdateLane(const Model& model, int beam, const beam_kernel::LinearInput<double>& fixed,
                const BeamVec& q, double L, const Histories& base, Histories& next,
                Workspace& ws, beam_kernel::LinearInput<double>& loads);

// Books the rest of an intact beam's step (UpdateLane booked q, g and the
// strain work ½(g0 + g)·Δq): damping work and power P, peaks, and the
// per-beam outputs (total force g + gd, length L).
void BookLane(const Model& model, int beam, const BeamVec& g, const BeamVec& gd, double L,
              double P, double dt, const Histories& base, Histories& next, Workspace& ws);

// Lane l of nonlinear block k on its own (NonlinearBlock<double>), intact
// at the start of the step. Out of line on purpose: it is baseline code
// whichever instruction set's pass calls it. Scalar code compiled inside
// the AVX-512 clone is not safe: GCC 12's SLP vectorizer pairs scalar
// a*b - c*d / a*b + c*d (quaternion products) into vfmaddsub/vfmsubadd
// even with -ffp-contract=off (AVX-512F implies FMA), which rounds once
// instead of twice and so changes the bits. The D4 code has no such pairs
// to find (tests/engine/kernel_table_test.cc, the whip with a rupture).
void OneLane(const Model& model, int k, int l, const BodyStates& y, const Histories& base,
             double dt, Histories& next, Workspace& ws);

}  // namespace openkrash::nonlinear_beam
