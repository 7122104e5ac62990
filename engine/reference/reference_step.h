#pragma once
// The reference step: one KRASH step written for clarity, not speed, in
// plain Eigen, one mass and one beam at a time (docs/architecture.md, "The
// reference step"). It is what the fast step (integrator.cc, dynamics.cc,
// beam.cc through the lane passes of engine/simd/) must compute, and where
// a newcomer reads the method: the predictor-corrector of docs/method.md
// ("Time integration"), Newton-Euler for each rigid mass, and the
// co-rotational linear beam of docs/beams.md derived again from its
// formulas (not from beam_kernel.h). Used only by tests
// (tests/engine/reference_step_test.cc); the openkrash program does not
// link it.
//
// It works on the engine's State (the data of the method: kinematics at t
// and t - Δt, rates, histories), so that both steps start from the same
// numbers. What it covers: free and fixed masses, gravity, linear beams
// (every end fixity, shear, stiffness-proportional damping) written here;
// nonlinear (KR, hinge, rupture) beams with their kinematics, damping and
// node loads written here too and only their Figure-6 update, governors,
// hinges and rupture checks shared with the engine (nonlinear_beam.h: the
// rules, one lane at a time; the engine's lane pass around them is what
// this checks); ground springs (crush, soil, friction, struts) through the
// engine's own scalar ComputeSpringForces, which has no lane code. The
// shared rules are verified by their own tests against closed forms and
// independent integrations. Not covered: prescribed motions and loads,
// lift, aerodynamic surfaces, half models, the verlet integrator (Covers()
// says why a model is outside).
#include <string>

#include "engine/model.h"
#include "engine/state.h"
#include "engine/workspace.h"

namespace openkrash::reference {

// False, with the reason, for a model the reference does not cover.
bool Covers(const Model& model, std::string* why);

// One step of the KRASH predictor-corrector from `state` (t -> t + Δt),
// with the engine's self-start on the first step. `ws` is scratch of the
// model (MakeWorkspace); the engine's spring and nonlinear-beam functions
// read the rotation matrices and ground-axes rates from it.
void StepKrash(const Model& model, State& state, Workspace& ws);

// f(y) at time t: the accelerations of every mass, with beam and spring
// histories advanced from `base` into `next` over a step of length dt. A
// trial evaluation (commit = false) writes no linear-beam history.
void Accelerations(const Model& model, double t, const BodyStates& y, const Histories& base,
                   double dt, bool commit, Histories& next, BodyRates& f, Workspace& ws);

// One linear beam b at kinematics y from its history s0: the node loads
// (force on node j, node i gets minus it; moments on the two masses about
// their c.g.s, ground axes) and the new history.
struct LinearBeamResult {
  Vec3 F_j, M_i, M_j;
  BeamState next;
};
LinearBeamResult LinearBeam(const Model& model, int b, const BodyStates& y, const BeamState& s0);

}  // namespace openkrash::reference
