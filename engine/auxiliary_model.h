#pragma once
// Model data of the auxiliary calculations (docs/method.md, "Auxiliary
// results"; issue 5): occupants
// (spinal DRI, Brinkley, HIC, SI), occupiable volumes, and which masses keep
// a full-rate accelerometer history for the phaseless CFC filter. Filled by
// CompileAuxiliary (compile_auxiliary.cc); read by Monitors (monitors.cc).
// These results are computed from the motion and never feed back into it.
//
// Accelerations. Every measure is driven by the ACCELEROMETER reading of a
// mass (specific force: kinematic acceleration minus gravity, in the mass's
// body axes; zero in free fall, -1 g along body z for a mass at rest on the
// ground, since z points down), as crash tests measure it.
//
// DRI axis and sign. dri_axis is "x", "y" or "z" (body axis of the occupant's
// mass, normally the seat), optionally prefixed "-" to flip it. The DRI input
// is  a_spine = sign * reading[axis] / g  with
//   "z": sign = -1  (z is down: the seat pan pushing the occupant UP reads
//                    negative; that is spinal compression, eyeballs down);
//   "x": sign = +1  (the seat back pushing the chest forward, eyeballs in);
//   "y": sign = +1;
// and "-x", "-y", "-z" use the opposite sign (an aft-facing seat, or a mass
// whose body axes are turned). A vertical crash (the seat decelerating an
// occupant that falls in +z) therefore gives a positive DRI with "z".
// The occupant starts in static equilibrium on the reading at t = 0 (DRI(0)
// = that reading: 0 in free fall, 1 sitting at rest in 1 g).
//
// Volumes. Corners and watched points are points fixed on masses (a node:
// its mass and body-axes offset; a mass: its c.g.). The kind (polygon,
// hexahedron, convex hull; volume.h) is fixed at compile time from the
// corners' initial positions.
#include <string>
#include <utility>
#include <vector>

#include "engine/math.h"
#include "engine/volume.h"

namespace openkrash {

struct ModelSpec;   // spec.h
struct Model;       // model.h
class Diagnostics;  // diagnostics.h

// A point rigidly attached to a mass.
struct BodyPoint {
  int mass = -1;
  Vec3 offset_B = Vec3::Zero();  // body axes of the mass
};

// KRASH's second HIC method: a head of given mass and speed striking a
// surface with a load-deflection curve (injury.h SimulateHeadStrike), SI.
struct HeadImpactModel {
  double mass_kg = 0;
  double velocity_mps = 0;
  std::vector<std::pair<double, double>> curve;  // (d m, F N)
  double k_unload = 0;                           // N/m, <= 0: initial slope
};

struct AuxiliaryModel {
  bool compiled = false;  // CompileAuxiliary ran (it is idempotent)

  // --- occupants (noccupant) ---
  int noccupant = 0;
  std::vector<std::string> occupant_id;
  std::vector<int> occupant_mass;         // seat (or head) mass
  std::vector<int> occupant_dri_axis;     // body axis 0, 1, 2
  std::vector<double> occupant_dri_sign;  // +1 / -1, see above
  std::vector<bool> occupant_hic;         // HIC/SI from the mass's resultant
  std::vector<int> occupant_head;         // index into head_impact, -1 none
  std::vector<HeadImpactModel> head_impact;

  // --- occupiable volumes (nvolume); corners and watch points as ranges
  // [begin[v], begin[v+1]) into the flat point arrays ---
  int nvolume = 0;
  std::vector<std::string> volume_id;
  std::vector<VolumeShape::Kind> volume_kind;
  std::vector<double> volume_initial;     // length^3 (length^2 for a polygon)
  std::vector<int> volume_corner_begin;   // nvolume + 1
  std::vector<BodyPoint> volume_corners;
  std::vector<int> volume_watch_begin;    // nvolume + 1
  std::vector<BodyPoint> volume_watch;
  std::vector<std::string> volume_watch_id;

  // --- filters ---
  // Masses that keep a full-rate accelerometer history (role floor or seat,
  // or an occupant's mass) for the phaseless CFC filter at the end of the
  // run; every other mass only has the online lag filter. mass_record[i] is
  // the history slot of mass i or -1.
  std::vector<int> record_mass;
  std::vector<int> mass_record;  // nmass
  // First-order lag filter time constant (s): tau = 1/(2 pi fc) with fc the
  // -3 dB frequency of the run's CFC class (1.667 CFC; 100 Hz for CFC60).
  double lag_tau = 0;
};

// Validates spec.occupants and spec.volumes against the compiled masses and
// nodes of `model` (Compile fills node_id/node_mass/node_offset_B and the
// initial state before this call) and fills model.aux; problems go to `d`
// with the JSON Pointer of the offending value. Idempotent: model.aux is
// rebuilt from scratch each call.
void CompileAuxiliary(const ModelSpec& spec, Model& model, Diagnostics& d);

}  // namespace openkrash
