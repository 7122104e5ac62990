#pragma once
// The kernel table: every pass that runs over lanes (lanes.h), one function
// pointer each, instantiated per instruction set in clones.cc. A Workspace
// holds the table its Simulation runs with (MakeWorkspace, from
// DetectIsa(): chosen once, not per call); the physics files call
// `ws.kernels->...` and contain no instruction-set code.
//
// Adding a kernel (docs/architecture.md, "Adding a kernel"): write the pass
// once as a template over the lane type T (and kT, the AVX-512VL
// transposes, for passes over per-mass arrays) in the physics file's
// *_lanes.h header, add its pointer here, and one line per Isa in
// clones.cc; the table of each Isa then has it. Every pointer is set for
// every Isa (a table in clones.cc that misses one does not compile).
namespace openkrash {
struct Model;
struct State;
struct BodyStates;
struct BodyRates;
struct Histories;
struct Workspace;
class Monitors;
}  // namespace openkrash

#include "engine/simd/isa.h"

namespace openkrash::simd {

struct Kernels {
  Isa isa;
  // Rotation matrices ws.R_WB and ground-axes rates ws.w_W of y; clears the
  // load totals ws.force_W, ws.torque_W (newton_euler_lanes.h).
  void (*rotations)(const Model& model, const BodyStates& y, Workspace& ws);
  // Newton and Euler for every mass as if free (newton_euler_lanes.h).
  void (*newton_euler)(const Model& model, const BodyStates& y, BodyRates& f,
                       const Workspace& ws);
  // The linear beams, block by block (beam_lanes.h); `commit` as
  // Evaluation::kCommit.
  void (*linear_beams)(const Model& model, const BodyStates& y, const Histories& base, double dt,
                       Histories& next, Workspace& ws, bool commit);
  // The nonlinear beams, block by block, their hysteresis, hinges and
  // rupture checks lane by lane (nonlinear_beam_lanes.h).
  void (*nonlinear_beams)(const Model& model, const BodyStates& y, const Histories& base,
                          double dt, Histories& next, Workspace& ws);
  // The KRASH predictor and corrector over the masses (krash_lanes.h).
  void (*krash_predict)(const Model& model, State& state, Workspace& ws);
  void (*krash_correct)(const Model& model, State& state, Workspace& ws);
  // Accelerometer readings, lag filters and their peaks (readings_lanes.h).
  void (*readings)(const Model& model, const State& state, const Workspace& ws, double decay,
                   double ramp, Monitors& monitors);
};

// The table for `isa`; CpuSupports(isa) must hold.
const Kernels& KernelsFor(Isa isa);

// KernelsFor(DetectIsa()).
const Kernels& DefaultKernels();

}  // namespace openkrash::simd
