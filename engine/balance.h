#pragma once
// Initial balance ("initial": {"balance": true}; KRASH 85's
// initial balance): start the model in static equilibrium, resting on its
// springs and gear or flying with lift = weight, with its beams and springs
// preloaded, so that nothing rings before the impact.
//
// The static problem. Unknowns: the position p_i and attitude q_i of every
// free mass (a rotation vector φ_i, q_i = exp(φ_i) q_i⁰, in ground axes).
// Residual: the load on each free mass with every velocity zero, as the
// engine's own force evaluation gives it (ComputeAccelerations from virgin
// histories with Δt = 0: beams K q, springs on their loading curves, struts
// static, friction unstretched), plus the aerodynamic load of the flight
// condition as given (initial attitude and velocity), held fixed while the
// masses move (the balance does not re-trim: a flying model needs a
// trimmed attitude, else its pitching moment has no equilibrium):
//     r_i = m_i a_i + F_aero,i,     ρ_i = I_i ω̇_i (ground axes) + M_aero,i.
// Equilibrium is r = 0. With aerodynamic surfaces the resultant along the
// initial velocity (drag less the weight's share along the path: no thrust
// is modelled) cannot vanish; it is relieved by inertia: every mass takes
// the same deceleration along the path, r_i -= m_i a_path (KRASH's steady
// flight), while everything across the path and every moment must balance.
//
// Solution: Newton's method on the residual scaled to g (rows: r_i / (m_i g),
// ρ_i / (m_i g L)), the Jacobian by central differences of the force
// evaluation, each step the minimum-norm least-squares solution (complete
// orthogonal decomposition: directions nothing resists, such as sliding on
// frictionless ground, stay where they are), with a backtracking line
// search. When Newton from the initial position fails (a flexible
// structure with large deflections), the loads are applied in steps
// (continuation on r(x) - (1 - λ) r(0), λ from 0 to 1, a step that fails
// halved). Converged when every mass's residual acceleration is below
// kBalanceTolerance_g; if the iteration stalls above it the model has no
// static equilibrium (e.g. nothing holds it up, or a spring meant to carry
// it does not touch the ground) and Compile refuses it.
// The committed histories of the final evaluation are the preloads the run
// starts from (Model::init_histories).
#include <string>
#include <vector>

#include "engine/model.h"

namespace openkrash {

inline constexpr double kBalanceTolerance_g = 1e-6;

struct BalanceReport {
  bool ok = false;
  std::string message;              // why not, when !ok
  int iterations = 0;               // Newton steps taken
  std::vector<double> residual_g;   // per mass: |residual acceleration| / g (translation)
  std::vector<double> residual_rot_g;  // per mass: |I⁻¹ ρ| L / g (rotation, as a tip acceleration)
  double path_deceleration = 0;     // relieved along the initial velocity, model length/s²
};

// Solves the static problem for `model` (compiled, with its initial
// positions, attitudes and velocities) and, when it converges, moves the
// free masses to the equilibrium and sets model.init_histories. Throws
// nothing; the caller turns !ok into an input error.
BalanceReport SolveInitialBalance(Model& model);

}  // namespace openkrash
