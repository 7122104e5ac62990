#pragma once
// Model: everything about a run that never changes while it runs. Built once
// by Compile() from a Spec, then shared const by every thread (a sweep runs
// many States against Models built from one base file). Arrays by object
// kind, indices not names; sizes are n<object>. Quantities are in the
// model's own consistent unit system (SI, in-lbf-s or mm-t-s; see units.h).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "engine/aero.h"
#include "engine/auxiliary_model.h"
#include "engine/curve.h"
#include "engine/gear.h"
#include "engine/math.h"
#include "engine/table.h"
#include "engine/units.h"

namespace openkrash {

struct Histories;  // state.h

enum class MassKind { kFree, kFixed, kPrescribed };
enum class MassRole { kOther, kFloor, kSeat };
enum class Integrator { kKrash, kVerlet };
enum class EndFixity { kFixed, kPinned };

// Generalised beam coordinates (beam.h): q = (δ, θi_x, θi_y, θi_z, θj_x,
// θj_y, θj_z): elongation and the end rotations relative to the co-rotating
// beam frame E. The KRASH deflections (x, y, z, θx, θy, θz) of node j
// relative to node i follow from q (BeamDeflections).
inline constexpr int kBeamQ = 7;
using BeamVec = std::array<double, kBeamQ>;

// Field order of a beam block's constants (Model::BeamBlock::c).
enum BeamField : int {
  kBlockRi = 0,   // node offset i, body axes (3)
  kBlockRj = 3,   // node offset j (3)
  kBlockQi = 6,   // beam frame at end i in its body, w x y z (4)
  kBlockQj = 10,  // at end j (4)
  kBlockL0 = 14,  // initial length
  kBlockKa = 15,  // axial stiffness
  kBlockKt = 16,  // torsion stiffness
  kBlockKy = 17,  // bending block about y on (θi, θj), condensed for the end fixity (3)
  kBlockKz = 20,  // about z (3)
  kBlockCd = 23,  // damping coefficients: axial, torsion, bend-y, bend-z (4)
  kBeamFields = 27,
};

// A prescribed time history at a mass: acceleration (kinematic mass), or an
// applied force or moment (free mass).
struct PrescribedLoad {
  enum class Quantity { kAcceleration, kForce, kMoment } quantity;
  int axis = 2;          // 0 x, 1 y, 2 z
  bool body_frame = false;
  int mass = -1;
  Table table;           // time -> value
};

struct Model {
  std::string name;
  std::string source_file;
  std::string source_text;  // for provenance in results
  UnitSystem units;
  double gravity = 0;  // along +z (down), model length / s²
  double g_unit = 0;   // one g for injury values, model length / s²

  // --- run settings ---
  double t_end = 0, dt = 0, output_dt = 0;
  int output_every = 1;  // output_dt / dt, rounded
  Integrator integrator = Integrator::kKrash;
  double divergence_factor = 3.0;  // see simulation.h
  int filter_cfc = 60;
  // Result storage (docs/results-format.md, "Storage"): time histories as
  // float64 instead of float32; the codec name, "" for the default.
  bool output_float64 = false;
  std::string output_compression;

  // --- stable step estimate (stable_dt.cc) ---
  double dt_stable = 0;         // s, for the chosen integrator
  double omega_max = 0;         // rad/s, Gershgorin bound
  std::string stiffest;         // "beam \"x\"" or "spring \"y\""
  std::vector<std::string> warnings;  // from Compile, for `check` and logs

  // --- masses (nmass) ---
  int nmass = 0;
  std::vector<std::string> mass_id;
  std::vector<double> mass_m;          // mass
  std::vector<double> mass_inv_m;      // 1 / mass (Newton multiplies: no division per step)
  std::vector<Mat3> mass_I;            // inertia tensor, body axes
  // The tensor and its inverse, element k = 3 row + column of every mass
  // in turn: the Newton-Euler pass over lanes of four masses (dynamics.cc)
  // reads each element of four masses with one vector load. Set by Compile().
  std::array<std::vector<double>, 9> mass_I_soa, mass_Iinv_soa;
  std::vector<MassKind> mass_kind;
  // Masses that are not free (fixed, prescribed), and those that are not
  // free or carry lift, in index order: the per-step loops that only such
  // masses need (kinematics, external power) walk these. Set by Compile().
  std::vector<int> mass_kinematic, mass_with_power;
  std::vector<MassRole> mass_role;
  std::vector<Vec3> mass_lift_W;       // constant lift force, ground axes
  std::vector<int> mass_accel_table;   // index into prescribed, -1 none

  // --- aerodynamic surfaces (aero.h) ---
  std::vector<AeroSurface> aero;

  // --- symmetry (docs/gear-and-aero.md): a half model about y = 0; its free masses on
  // the plane, held in y, roll and yaw (ComputeAccelerations) ---
  bool half_model = false;
  std::vector<int> mass_on_plane;

  // --- prescribed loads and motions ---
  std::vector<PrescribedLoad> prescribed;

  // --- nodes (nnode): points fixed on masses ---
  int nnode = 0;
  std::vector<std::string> node_id;
  std::vector<int> node_mass;
  std::vector<Vec3> node_offset_B;     // in the mass's body axes

  // --- beams (nbeam) ---
  int nbeam = 0;
  std::vector<std::string> beam_id;
  std::vector<int> beam_mass_i, beam_mass_j;
  // The constants of each beam's deformation and loads (node offsets,
  // initial frames and length, stiffnesses with the bending blocks
  // condensed for the end fixity, damping coefficients) are stored once,
  // lane by lane, in beam_blocks / beam_nl_blocks below: GetBeamConstants
  // (beam.h) reads one beam's.
  std::vector<bool> beam_damp_kr;
  // Section data for stresses (0 when the beam was given by stiffnesses).
  std::vector<std::array<double, 6>> beam_section;  // A, Iy, Iz, J, cy, cz
  std::vector<double> beam_yield, beam_ultimate;    // 0 = unknown
  // Nonlinear beams (beam.h): per KRASH direction x, y, z, θx, θy, θz the
  // curve index (-1: linear, KR = 1) and the elastic stiffness that KR is
  // relative to (the curve's initial slope, or the beam's own stiffness in
  // that direction for KR tables).
  std::vector<std::array<int, 6>> beam_curve;
  std::vector<std::array<double, 6>> beam_kdir;
  // Plastic hinge moments [end i/j][about y/z], 0 = no hinge.
  std::vector<std::array<std::array<double, 2>, 2>> beam_hinge;
  // Rupture: |deflection| limits per direction (0 = none), and load
  // interaction curves (P1/P1a)^a + (P2/P2a)^b >= 1.
  std::vector<std::array<double, 6>> beam_rupture_limit;
  struct Lic {
    int load1 = 0, load2 = 0;  // 0..5: Fx Fy Fz Mx My Mz
    double p1 = 1, p2 = 1, a = 1, b = 1;
  };
  std::vector<std::vector<Lic>> beam_lic;
  std::vector<bool> beam_nonlinear;  // any curve, hinge or rupture rule
  // Every beam's constants in blocks of four, laid out lane by lane for
  // the lane passes (beam_lanes.h): c[field][lane], fields BeamField below.
  // beam_blocks holds the linear beams in model order, beam_nl_blocks the
  // nonlinear ones in beam_nonlinear_ids order; a last partial block
  // repeats its last beam. This is the only copy (PackBeamBlocks, beam.h);
  // code that wants one beam's constants calls GetBeamConstants.
  struct BeamBlock {
    std::array<int, 4> beam{};
    int n = 0;
    std::array<std::array<double, 4>, kBeamFields> c{};
  };
  std::vector<BeamBlock> beam_blocks;
  std::vector<BeamBlock> beam_nl_blocks;
  std::vector<int> beam_nonlinear_ids;  // in model order
  std::vector<int> beam_nl_slot;        // per beam: index in beam_nonlinear_ids, or -1
  std::vector<int> beam_lane;           // per beam: 4 block + lane in beam_blocks, or -1
                                        // (a nonlinear beam: 4 block + lane in
                                        // beam_nl_blocks is its beam_nl_slot)

  // --- curves shared by beams and springs (curve.h) ---
  std::vector<std::string> curve_id;
  std::vector<Curve> curves;

  // --- external springs (nspring), ground contact (ground.h) ---
  int nspring = 0;
  std::vector<std::string> spring_id;
  std::vector<int> spring_mass;
  std::vector<Vec3> spring_r_B;        // attachment point, body axes
  std::vector<int> spring_axis;        // -1 ground normal, else body axis 0..2
  std::vector<Vec3> spring_axis_B;     // unit push direction (body axes)
  std::vector<double> spring_length;   // free length, attachment to tip
  std::vector<int> spring_curve;       // index into curves
  std::vector<double> spring_k_unload; // elastic unloading slope
  std::vector<double> spring_c;        // damping, force per crush rate
  std::vector<double> spring_mu_s, spring_mu_k;  // static, sliding friction
  std::vector<double> spring_k_stick;  // tangential stick stiffness
  // Landing gear (gear.h): per spring the index of its oleo strut in
  // `gear`, or -1 for a crush spring.
  std::vector<int> spring_gear;
  std::vector<OleoStrut> gear;

  // --- ground ---
  double ground_slope = 0;   // rad about ground y
  Vec3 ground_normal{0, 0, 1};  // unit, pointing into the ground
  double ground_mu = 0;
  int ground_soil_curve = -1; // soil crush curve in series, -1 rigid ground
  double ground_k_soil = 0;   // soil unloading slope

  // --- occupants, occupiable volumes (auxiliary.h): computed from the
  // motion, never fed back into it ---
  AuxiliaryModel aux;

  // Initial state, in generalised form, filled by Compile.
  std::vector<Vec3> init_p, init_v, init_w_B;
  std::vector<Quat> init_q;
  // Initial balance (balance.h): the preloaded histories the run starts
  // from (null: all zero), and the residual acceleration per mass (g)
  // that `openkrash check` and `run` print.
  std::shared_ptr<const Histories> init_histories;
  bool balanced = false;
  int balance_iterations = 0;
  std::vector<double> balance_residual_g, balance_residual_rot_g;
  double balance_path_deceleration = 0;  // model length/s², relieved along the flight path
};

}  // namespace openkrash
