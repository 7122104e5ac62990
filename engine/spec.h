#pragma once
// Spec: plain structs that mirror the model file (openkrash.model/1) one to
// one. Nothing here is validated beyond JSON types: Compile() (compile.h) is
// the one place that checks values, resolves names and converts units. Each
// object remembers the JSON Pointer it came from so that messages can name it.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace openkrash {

using Vec3Spec = std::array<double, 3>;
using TablePoints = std::vector<std::array<double, 2>>;

// A table of (x, y) pairs (time histories, curves).
struct TableSpec {
  TablePoints points;
  std::string path;
};

// A named curve (docs/model-format.md "curves", docs/curves.md): a
// load-deflection table, a KR table, a standard
// curve with parameters, or a pair of one-sided curves.
struct CurveSpec {
  std::string id;
  std::string type;  // load_deflection | kr | pair | <standard curve name>
  TablePoints points;
  std::map<std::string, double> params;  // standard-curve parameters
  std::string tension, compression;      // for type "pair"
  std::string path;
};

// A position given either in ground axes or in airplane stations.
struct PositionSpec {
  bool stations = false;
  Vec3Spec xyz{0, 0, 0};  // ground frame, or (FS, BL, WL) when stations
  std::string path;
};

struct PrescribedSpec {
  std::string quantity;  // acceleration | force | moment
  std::string axis;      // x | y | z
  std::string frame;     // ground | body
  TableSpec table;
  std::string path;
};

struct MassSpec {
  std::string id;
  std::optional<double> mass, weight;
  std::array<double, 3> inertia{0, 0, 0};   // Ixx, Iyy, Izz (body axes)
  std::array<double, 3> products{0, 0, 0};  // Ixy, Ixz, Iyz = ∫xy dm, ...
  PositionSpec position;
  std::string role = "other";  // floor | seat | other
  bool fixed = false;
  std::optional<Vec3Spec> velocity;  // own initial velocity (prescribed masses)
  std::optional<double> lift_force;   // constant upward force
  std::optional<double> lift_factor;  // fraction of weight carried by lift
  std::vector<PrescribedSpec> prescribed;  // acceleration, or force/moment loads
  std::string path;
};

struct NodeSpec {
  std::string id;
  std::string mass;
  Vec3Spec offset{0, 0, 0};  // body axes of the mass (reference attitude)
  std::optional<PositionSpec> position;  // alternative: absolute position
  std::string path;
};

struct SectionSpec {
  std::optional<std::string> material;
  std::optional<double> E, G, A, Iy, Iz, J, Asy, Asz;
  std::optional<double> cy, cz;  // extreme-fibre distances for stress
  std::string path;
};

// Direct stiffnesses per direction, cantilever sense: node j relative to
// node i (e.g. from a test). All six must be given (Compile refuses a
// missing one); 0 is a direction that carries nothing.
struct StiffnessSpec {
  std::optional<double> x, y, z, rx, ry, rz;
  std::string path;
};

struct HingeSpec {
  std::string end;   // i | j | both
  std::string axis;  // y | z | both
  double moment = 0;
  std::string path;
};

struct RuptureSpec {
  std::map<std::string, double> limits;  // direction -> |deflection| limit
  struct Lic {
    std::string load1, load2;  // e.g. "Fx", "My"
    double p1 = 0, p2 = 0, a = 1, b = 1;
    std::string path;
  };
  std::vector<Lic> lic;
  std::string path;
};

struct BeamSpec {
  std::string id;
  std::string from, to;  // node or mass ids
  std::optional<SectionSpec> section;
  std::optional<StiffnessSpec> stiffness;
  std::optional<double> length;  // overrides the geometric length for stiffness
  std::string ends = "fixed-fixed";
  double damping_ratio = 0;
  bool damping_scaled_by_kr = false;
  std::optional<Vec3Spec> orientation;  // vector fixing the beam y axis
  std::map<std::string, std::string> kr;  // direction -> curve id
  std::map<std::string, std::string> kr_tension, kr_compression;
  std::vector<HingeSpec> hinges;
  std::optional<RuptureSpec> rupture;
  std::string path;
};

// An oleo-pneumatic strut (spring "type": "oleo", gear.h): the docs/gear-and-aero.md
// words, plus p_atm, stop_stiffness and seal_velocity.
struct OleoSpec {
  std::optional<double> piston_area, p0, v0, n, stroke, hydraulic_area, oil_density;
  std::optional<double> seal_friction, seal_velocity, p_atm, stop_stiffness;
  bool has_orifice = false;
  std::optional<double> cd, orifice_area;
  std::optional<TablePoints> metering_pin;
  std::string orifice_path;
  bool has_tire = false;
  std::string tire_curve;                // a curve id, or
  std::optional<double> tire_stiffness;  // a linear tire
  std::string tire_path;
};

struct SpringSpec {
  std::string id;
  std::string at;  // mass or node id
  Vec3Spec offset{0, 0, 0};
  std::string direction = "ground_normal";  // x | y | z | -x | ... | ground_normal
  double length = 0;
  std::string crush;  // curve id
  std::optional<double> stiffness;          // linear spring instead of a curve
  std::optional<double> unload_stiffness;   // default: initial slope
  double damping = 0;
  std::optional<double> friction;           // sliding; default ground friction
  std::optional<double> static_friction;    // default = sliding
  std::string type = "crush";               // crush | oleo
  std::optional<OleoSpec> oleo;             // when type is oleo
  std::string path;
};

struct OccupantSpec {
  std::string id;
  std::string mass;
  std::string dri_axis = "z";
  bool hic = false;
  std::optional<std::map<std::string, double>> head_impact;
  std::string head_curve;
  std::string path;
};

struct VolumeSpec {
  std::string id;
  std::vector<std::string> corners;
  std::vector<std::string> watch;  // masses or nodes checked for penetration
  std::string path;
};

// Aerodynamics from stability derivatives (docs/gear-and-aero.md, aero.h).
struct AeroSpec {
  std::vector<std::pair<std::string, double>> at;  // masses and their shares
  std::optional<double> air_density, reference_area, reference_chord;
  double CL0 = 0, CL_alpha = 0, CD0 = 0, CD_alpha2 = 0, Cm0 = 0, Cm_alpha = 0, Cm_q = 0;
  std::string path;
};

struct RunSpec {
  double t_end = 0.1, dt = 1e-5, output_dt = 1e-4;
  std::string integrator = "krash";  // krash | verlet
  double divergence_factor = 3.0;  // E_TOT may grow by this share of the energy put in
  std::string filter_class = "CFC60";
  // Result storage (docs/results-format.md, "Storage").
  std::string output_precision = "float32";  // float32 | float64
  std::string output_compression;            // none | deflate; "" = default
  std::string path = "/run";
};

struct InitialSpec {
  Vec3Spec velocity{0, 0, 0};
  Vec3Spec angular_velocity{0, 0, 0};  // rad/s, body axes (p, q, r)
  double roll_deg = 0, pitch_deg = 0, yaw_deg = 0;
  std::optional<double> height;
  std::string height_of;  // "" = lowest spring tip; else a mass id
  bool balance = false;   // start in equilibrium: lift = weight
  std::string path = "/initial";
};

struct GroundSpec {
  double slope_deg = 0;
  double friction = 0;
  std::optional<double> static_friction;
  std::optional<double> stiffness;  // soil stiffness (force per deflection)
  std::string soil_curve;           // soil load-deflection curve id
  std::string path = "/ground";
};

struct StationsSpec {
  double fs_ref = 0, bl_ref = 0, wl_ref = 0;
  bool bl_positive_right = true;
};

struct ModelSpec {
  std::string file;  // for messages
  std::string text;  // the original document, for provenance
  std::string name;
  std::string units = "SI";
  std::optional<double> gravity;
  std::string symmetry = "none";  // none | y=0 (a half model, docs/gear-and-aero.md)
  RunSpec run;
  InitialSpec initial;
  GroundSpec ground;
  StationsSpec stations;
  std::vector<MassSpec> masses;
  std::vector<NodeSpec> nodes;
  std::vector<CurveSpec> curves;
  std::vector<BeamSpec> beams;
  std::vector<SpringSpec> springs;
  std::vector<OccupantSpec> occupants;
  std::vector<VolumeSpec> volumes;
  std::vector<AeroSpec> aero;
};

}  // namespace openkrash
