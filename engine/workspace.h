#pragma once
// Workspace: the per-step scratch of a Simulation, sized once by
// MakeWorkspace (simulation.h) so that Step() never allocates
// (tests/engine/no_alloc_test.cc). Nothing here carries the future: what
// does is State (state.h). It also holds the kernel table the run uses
// (simd/kernels.h), chosen once when the workspace is made.
#include <array>
#include <vector>

#include "engine/math.h"
#include "engine/model.h"
#include "engine/simd/kernels.h"
#include "engine/state.h"

namespace openkrash {

// What an evaluation of f(y) is for. A trial one (KRASH predictor, the
// self-start) only needs the loads: the integrator evaluates again at the
// state it commits, whose histories, energies and outputs are kept.
enum class Evaluation { kTrial, kCommit };

struct Workspace {
  // The passes over lanes, for the instruction set chosen once
  // (MakeWorkspace: simd::DefaultKernels(); tests may set another).
  const simd::Kernels* kernels = nullptr;
  BodyStates y_trial;
  BodyRates f_trial;
  // Rotation matrices of the state being evaluated, one array per element
  // (k = 3 row + column) over the masses: the lane passes of newton_euler_lanes.h
  // write and read four masses' elements at once; ground springs and the
  // monitors read one mass's, R(i). (The beam kernel rebuilds them from
  // the attitudes in its registers, the same bits.)
  std::array<std::vector<double>, 9> R_WB;
  Mat3 R(int i) const {
    Mat3 R;
    for (int k = 0; k < 9; ++k) R(k / 3, k % 3) = R_WB[k][i];
    return R;
  }
  void SetR(int i, const Mat3& R) {
    for (int k = 0; k < 9; ++k) R_WB[k][i] = R(k / 3, k % 3);
  }
  std::vector<Eigen::Vector4d> qdot;  // KRASH: attitude rates at t, predictor to corrector
  std::vector<Vec3> w_W;      // angular velocity in ground axes
  std::vector<Vec3> force_W;  // total applied force per mass
  std::vector<Vec3> torque_W; // total applied moment per mass, ground axes
  Histories h_trial;
  // Per-beam results of the last committed evaluation, for output: total
  // generalised force (elastic + damping) and length. Linear beams write
  // them only while record_beam_outputs is set (Simulation::Step sets it
  // for output steps): they are 64 bytes a beam per step that only an
  // output row reads.
  bool record_beam_outputs = true;
  std::vector<BeamVec> beam_g_total;
  std::vector<double> beam_length;
  // Nonlinear-beam results of the last evaluation (beam.cc), per beam:
  std::vector<std::array<double, 6>> beam_kr;         // KR per direction x,y,z,θx,θy,θz
  std::vector<std::array<double, 6>> beam_perm_set;   // permanent set per direction
  std::vector<std::array<int, 6>> beam_branch;        // hysteresis mode per direction
  // Per beam and direction: where its curve was last read (a search hint,
  // Curve::LoadAndSlope; no result depends on it, so it is not State).
  std::vector<std::array<int, 6>> beam_curve_hint;
  double external_power = 0;
  double time = 0;  // of the evaluation in progress
};

}  // namespace openkrash
