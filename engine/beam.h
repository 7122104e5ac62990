#pragma once
// Massless 12-DOF beams between two nodes, in a co-rotating frame.
//
// The beam frame E has its x axis along the chord from node i to node j at
// every instant; its spin about x is that of the mean of the two end
// frames. Rigid-body motion is removed by measuring each end's rotation
// relative to E, which leaves seven generalised coordinates
//     q = (δ, θi_x, θi_y, θi_z, θj_x, θj_y, θj_z)
// with δ = L - L0 and θ the rotation vectors of the ends relative to E. The
// six-by-six of a 12-DOF beam collapses onto q exactly, because the lateral
// end translations relative to the chord are zero by construction.
// Generalised forces g = K q (axial N, end moments conjugate to θi, θj)
// give the node loads by virtual work: their power is exactly -g·q̇, with
// q̇ from the exact angular velocity of E and the tangent of the log map
// (the physical end moments are J⁻ᵀ(θ) g), so the element is conservative
// at any twist and bending. docs/beams.md derives the loads:
//     F_j = -N e_x + (S × e_x)/L - σ chord_spin,   F_i = -F_j,
//     moments on the nodes -(M_i - σ spin_a), -(M_j - σ spin_b),
// S = M_i + M_j, σ = S·e_x; for small rotations σ = 0 and M = E g.
// Shear deformation enters through Φ = 12 E I / (G A_s L²) in the bending
// blocks (Timoshenko), so a cantilever deflects P L³/3EI + P L/(G A_s).
//
// KRASH reports deflections of node j relative to node i in the frame of
// node i (cantilever sense): x = δ, y = -L θi_z, z = L θi_y, θx = θj_x -
// θi_x, θy = θj_y - θi_y, θz = θj_z - θi_z. KR factors, rupture limits and
// the deflection output use those six.
//
// Incremental load formulation: the elastic force is carried in the State
// and advanced as g ← g + K_t Δq, where K_t is the tangent stiffness of the
// current step (end fixity, hinges and KR factors change it).
//
// Nonlinearity (docs/curves.md; seed Figures 3 and 6):
// - Axial (x) and torsion (θx) with a curve follow it exactly through the
//   Figure-6 hysteresis (hysteresis.h): N = H(δ), T = H(θx).
// - Each bending block couples a lateral and a rotational direction, (z, θy)
//   on the y block and (y, θz) on the z block. Both directions' hysteresis
//   states are advanced; the first to go nonlinear becomes the block's
//   governor for the rest of the run, and its secant KR over the step
//   scales the whole block increment: Δg = KR K_t Δq. Before either goes
//   nonlinear, KR = 1.
// - Plastic hinges (per end, per bending axis): the end is fixed until its
//   moment reaches the hinge moment, then coded pinned (the moment is held,
//   the other end sees the condensed stiffness); when the rotation reverses
//   so that the fixed-coded increment would reduce the moment, the end is
//   fixed again (Figure 3). KR does not apply to a hinged end's moment. The
//   work ∫g·dq (SE) absorbs the plastic dissipation, so it never falls.
// - Rupture by |deflection| per direction or by a load interaction curve:
//   from then on the beam carries nothing; its time and cause are recorded.
#include <array>
#include <vector>

#include "engine/model.h"
#include "engine/state.h"
#include "engine/workspace.h"

namespace openkrash {

// Why a beam ruptured (BeamState::rupture_cause).
enum RuptureCause : int {
  kRuptureNone = 0,
  kRuptureDeflection = 1,  // + direction index 0..5 (x, y, z, θx, θy, θz)
  kRuptureLic = 7,         // + interaction-curve index
};
const char* DirectionName(int d);  // "x", "y", "z", "rx", "ry", "rz"

// Beam loads for all beams at kinematics y. Reads the committed histories
// `base` (linear, beams, beams_nl), writes the advanced ones to `next` (same sizes), adds the
// node loads to ws.force_W / ws.torque_W. ws.w_W must be set (the rotation
// matrices come from y.q_WB).
// A trial evaluation leaves linear beams' histories in `next`, their
// energies and ws's per-beam outputs unwritten (see Evaluation).
//
// Linear beams go through the kernel (beam_kernel.h) four at a time, with
// the instruction set of ws.kernels (simd/kernels.h, chosen when the
// workspace was made); every choice gives the same numbers
// (tests/engine/beam_batching_test.cc). Nonlinear beams follow, four at a
// time through the same kernel's pose and loads, their hysteresis, hinges
// and rupture checks lane by lane (nonlinear_beam_lanes.h).
void ComputeBeamForces(const Model& model, const BodyStates& y, const Histories& base,
                       double dt, Histories& next, Workspace& ws,
                       Evaluation eval = Evaluation::kCommit);
// The nonlinear beams alone (KR hysteresis, hinges, rupture), in model
// order: the second half of ComputeBeamForces, which the reference step
// (engine/reference/) shares.
void ComputeNonlinearBeamForces(const Model& model, const BodyStates& y, const Histories& base,
                                double dt, Histories& next, Workspace& ws);

// Beam b's history in h (linear beams live in h.linear, nonlinear ones in
// h.beams, Histories). Set writes every lane that carries the beam.
BeamState GetBeamHistory(const Model& model, const Histories& h, int b);
void SetBeamHistory(const Model& model, Histories& h, int b, const BeamState& s);
// Histories of the right sizes for the model, all zero.
void ResetHistories(const Model& model, Histories& h);

// One beam's constants (what Model::BeamBlock stores lane by lane).
struct BeamConstants {
  Vec3 r_i = Vec3::Zero(), r_j = Vec3::Zero();  // node offsets, body axes
  Quat q_iE0 = Quat::Identity(), q_jE0 = Quat::Identity();  // initial beam frame in the bodies
  double L0 = 0;                                 // initial length
  double ka = 0, kt = 0;                         // axial, torsion stiffness
  // Bending blocks on (θi, θj) as {a, b, c} of [a b; b c], about the beam
  // y axis (bending in the x-z plane) and about z, condensed for the end
  // fixity (CondenseBendingBlock).
  std::array<double, 3> ky{}, kz{};
  // Damping: generalised damping = cd * K * q̇ per block (axial, torsion,
  // bend-y, bend-z); cd = 2 ζ / ω of that block.
  std::array<double, 4> cd{};
};
BeamConstants GetBeamConstants(const Model& model, int beam);

// The bending block [a b; b c] with released (pinned) ends condensed out.
std::array<double, 3> CondenseBendingBlock(const std::array<double, 3>& k,
                                           const std::array<EndFixity, 2>& ends);

// Sorts the compiled beams into linear and nonlinear ones (beam_nonlinear,
// set) and stores `constants` (one per beam, in model order) as
// model.beam_blocks and beam_nl_blocks, with beam_nonlinear_ids,
// beam_nl_slot and beam_lane.
void PackBeamBlocks(Model& model, const std::vector<BeamConstants>& constants);

// Axial σ = N/A, the largest outer-fibre σ at end i and at end j (axial
// plus both bendings at the extreme fibres cy, cz) and the larger fibre
// stress over yield (0 when unknown), from elastic generalised forces g.
// Zero for a beam given by stiffnesses. Evaluated at output steps only.
std::array<double, 4> BeamStresses(const Model& model, int beam, const BeamVec& g);

// The six KRASH deflections (x, y, z, θx, θy, θz) from q and length L.
std::array<double, 6> BeamDeflections(const BeamVec& q, double L);

// Elastic stiffness K (7×7, row-major) for the end fixity of the beam.
void BeamStiffnessMatrix(const Model& model, int beam, double* K77);

// Elastic strain energy ½ qᵀ K q of a linear beam (tests).
double BeamLinearEnergy(const Model& model, int beam, const BeamVec& q);

}  // namespace openkrash
