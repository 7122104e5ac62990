#pragma once
// Energy balance (docs/energy-balance.md): E_TOT = KE + PE + SE + DE + CE + FE - EW is
// constant for exact integration. SE, DE, CE, FE and EW are accumulated
// work integrals (trapezoid on each committed step), so E_TOT - E_TOT(0)
// is the integrator's own error: the numerical damping of the krash scheme
// shows up there, not hidden in another term.
#include "engine/model.h"
#include "engine/state.h"

namespace openkrash {

struct EnergyTotals {
  double KE = 0;  // kinetic, free masses (translation + rotation)
  double PE = 0;  // gravitational, -m g z (ground z = 0)
  double SE = 0;  // beam strain work (elastic + absorbed)
  double DE = 0;  // damping dissipation, beams and springs
  double CE = 0;  // contact energy of ground springs: crush work + stick-spring energy
  double FE = 0;  // work dissipated by sliding friction (never decreases)
  double EW = 0;  // work done on the structure from outside
  double total = 0;
};

EnergyTotals ComputeEnergy(const Model& model, const State& state);
double MassKineticEnergy(const Model& model, const State& state, int i);

}  // namespace openkrash
