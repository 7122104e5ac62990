// The channel table (channels.h): every time history a run records, one
// row each. Samplers read the state at an output step; they never change
// it. Energies come from Monitors::energy_last, which CheckEnergy computed
// for this very step, so each output step computes the energy once.
#include "engine/channels.h"

#include <array>
#include <limits>

#include "engine/beam.h"
#include "engine/energy.h"
#include "engine/ground.h"
#include "engine/simulation.h"
#include "engine/volume.h"

namespace openkrash {
namespace {

void Put3(const Vec3& v, double*& out) {
  out[0] = v.x(), out[1] = v.y(), out[2] = v.z();
  out += 3;
}

template <class T, size_t N>
void PutN(const std::array<T, N>& v, double*& out) {
  for (size_t k = 0; k < N; ++k) *out++ = static_cast<double>(v[k]);
}

// Per-mass vectors of the state or the monitors.
template <class F>
void EachMass(const SampleContext& c, double* out, F f) {
  for (int i = 0; i < c.model.nmass; ++i) Put3(f(i), out);
}

double BeamLength(const SampleContext& c, int b) {
  return c.ws.beam_length[b] > 0 ? c.ws.beam_length[b] : GetBeamConstants(c.model, b).L0;
}

// One stress value of every beam (BeamStresses: axial N/A, outer fibre at
// end i, at end j, larger fibre stress / yield).
template <int K>
void BeamStress(const SampleContext& c, double* out) {
  for (int b = 0; b < c.model.nbeam; ++b) *out++ = c.stresses[b][K];
}

template <double EnergyTotals::*F>
void EnergyTotal(const SampleContext& c, double* out) {
  *out = c.mon.energy_last.*F;
}

// Models with oleo struts have the strut channels: one value per spring,
// NaN for the crush springs.
bool HasStruts(const Model& m) { return !m.gear.empty(); }
template <double GearState::*F>
void StrutValue(const SampleContext& c, double* out) {
  for (int k = 0; k < c.model.nspring; ++k)
    *out++ = c.model.spring_gear[k] >= 0 ? c.state.h.springs[k].gear.*F
                                         : std::numeric_limits<double>::quiet_NaN();
}

constexpr Entity kM = Entity::kMass, kB = Entity::kBeam, kS = Entity::kSpring,
                 kO = Entity::kOccupant, kV = Entity::kVolume, kW = Entity::kWatch,
                 kN = Entity::kNone;
constexpr Components k1 = Components::kScalar, k3 = Components::kXyz, k6 = Components::kDof6;
using Q = Quantity;

const ChannelDef kChannels[] = {
    // --- masses ---
    {"masses", "position", kM, k3, Q::kLength, "c.g. position, ground axes (z down)",
     [](const SampleContext& c, double* o) { EachMass(c, o, [&](int i) { return c.state.y.p_W[i]; }); }},
    {"masses", "velocity", kM, k3, Q::kVelocity, "c.g. velocity, ground axes",
     [](const SampleContext& c, double* o) { EachMass(c, o, [&](int i) { return c.state.y.v_W[i]; }); }},
    {"masses", "acceleration", kM, k3, Q::kAcceleration,
     "kinematic c.g. acceleration, ground axes (includes gravity)",
     [](const SampleContext& c, double* o) { EachMass(c, o, [&](int i) { return c.state.f.a_W[i]; }); }},
    {"masses", "accelerometer", kM, k3, Q::kAcceleration,
     "accelerometer reading: specific force (kinematic minus gravity), body axes; zero in free fall",
     [](const SampleContext& c, double* o) { EachMass(c, o, [&](int i) { return c.mon.accel_B[i]; }); }},
    {"masses", "acceleration_filtered", kM, k3, Q::kAcceleration,
     "accelerometer reading through KRASH's online first-order lag filter (corner 1.667 x the CFC "
     "of run.filter), at every integration step",
     [](const SampleContext& c, double* o) { EachMass(c, o, [&](int i) { return c.mon.accel_lag_B[i]; }); }},
    {"masses", "accelerometer_cfc", kM, k3, Q::kAcceleration,
     "accelerometer reading filtered by SAE J211/1 CFC (class run.filter) forward and backward "
     "(phaseless) at the integration step, sampled at /time: what floor_g_max reads; for floor, "
     "seat and occupant masses (NaN for the others); absent when the filter could not be applied",
     nullptr, true},
    {"masses", "euler_deg", kM, k3, Q::kDegrees, "attitude: roll, pitch, yaw (3-2-1 sequence)",
     [](const SampleContext& c, double* o) {
       EachMass(c, o, [&](int i) { return Vec3(Euler321FromQuat(c.state.y.q_WB[i]) / kDegToRad); });
     }},
    {"masses", "angular_velocity", kM, k3, Q::kAngularVelocity, "angular velocity p, q, r, body axes",
     [](const SampleContext& c, double* o) { EachMass(c, o, [&](int i) { return c.state.y.w_B[i]; }); }},
    {"masses", "angular_acceleration", kM, k3, Q::kAngularAcceleration, "angular acceleration, body axes",
     [](const SampleContext& c, double* o) { EachMass(c, o, [&](int i) { return c.state.f.dw_B[i]; }); }},
    {"masses", "KE", kM, k1, Q::kEnergy, "kinetic energy (translation and rotation)",
     [](const SampleContext& c, double* o) {
       for (int i = 0; i < c.model.nmass; ++i) *o++ = MassKineticEnergy(c.model, c.state, i);
     }},
    {"masses", "PE", kM, k1, Q::kEnergy, "gravitational energy -m g z (0 for fixed and driven masses)",
     [](const SampleContext& c, double* o) {
       const Model& m = c.model;
       for (int i = 0; i < m.nmass; ++i)
         *o++ = m.mass_kind[i] == MassKind::kFree ? -m.mass_m[i] * m.gravity * c.state.y.p_W[i].z() : 0.0;
     }},
    // --- beams ---
    {"beams", "force", kB, k3, Q::kForce,
     "load on the beam at end j, beam axes: axial (tension +), shear y, shear z",
     [](const SampleContext& c, double* o) {
       for (int b = 0; b < c.model.nbeam; ++b) {
         const BeamVec& g = c.ws.beam_g_total[b];
         const double L = BeamLength(c, b);
         Put3(Vec3(g[0], -(g[3] + g[6]) / L, (g[2] + g[5]) / L), o);
       }
     }},
    {"beams", "moment", kB, k3, Q::kMoment, "moment on the beam at end j, beam axes: torsion, My, Mz",
     [](const SampleContext& c, double* o) {
       for (int b = 0; b < c.model.nbeam; ++b) {
         const BeamVec& g = c.ws.beam_g_total[b];
         Put3(Vec3(g[4], g[5], g[6]), o);
       }
     }},
    {"beams", "deflection", kB, k6, Q::kDeflection,
     "node j relative to node i in the frame of node i: x, y, z (length), rx, ry, rz (rad)",
     [](const SampleContext& c, double* o) {
       for (int b = 0; b < c.model.nbeam; ++b)
         PutN(BeamDeflections(c.beams[b].q, BeamLength(c, b)), o);
     }},
    {"beams", "kr", kB, k6, Q::kOne, "stiffness reduction factor KR per direction",
     [](const SampleContext& c, double* o) {
       for (int b = 0; b < c.model.nbeam; ++b) PutN(c.ws.beam_kr[b], o);
     }},
    {"beams", "branch", kB, k6, Q::kOne, "hysteresis branch (mode) per direction (docs/curves.md)",
     [](const SampleContext& c, double* o) {
       for (int b = 0; b < c.model.nbeam; ++b) PutN(c.ws.beam_branch[b], o);
     }},
    {"beams", "permanent_set", kB, k6, Q::kDeflection, "permanent set per direction",
     [](const SampleContext& c, double* o) {
       for (int b = 0; b < c.model.nbeam; ++b) PutN(c.ws.beam_perm_set[b], o);
     }},
    {"beams", "stress_axial", kB, k1, Q::kStress, "axial stress N / A", BeamStress<0>},
    {"beams", "stress_i", kB, k1, Q::kStress, "largest outer-fibre stress at end i (axial + bending)",
     BeamStress<1>},
    {"beams", "stress_j", kB, k1, Q::kStress, "largest outer-fibre stress at end j (axial + bending)",
     BeamStress<2>},
    {"beams", "stress_ratio", kB, k1, Q::kOne,
     "larger outer-fibre stress / yield stress of the material (0 without one)", BeamStress<3>},
    {"beams", "SE", kB, k1, Q::kEnergy, "strain work of the beam (stored + absorbed)",
     [](const SampleContext& c, double* o) {
       for (int b = 0; b < c.model.nbeam; ++b) *o++ = c.beams[b].strain_work;
     }},
    {"beams", "DE", kB, k1, Q::kEnergy, "damping work of the beam",
     [](const SampleContext& c, double* o) {
       for (int b = 0; b < c.model.nbeam; ++b) *o++ = c.beams[b].damping_work;
     }},
    // --- springs ---
    {"springs", "force", kS, k1, Q::kForce, "axial load (crush + damping), compression +",
     [](const SampleContext& c, double* o) {
       for (const SpringState& sp : c.state.h.springs) *o++ = sp.force;
     }},
    {"springs", "crush", kS, k1, Q::kLength, "crush (tip penetration into the ground), > 0 in contact",
     [](const SampleContext& c, double* o) {
       for (const SpringState& sp : c.state.h.springs) *o++ = sp.crush.d;
     }},
    {"springs", "permanent_crush", kS, k1, Q::kLength, "permanent crush d_max - F_max / k_unload",
     [](const SampleContext& c, double* o) {
       for (const SpringState& sp : c.state.h.springs) *o++ = sp.crush.d_perm;
     }},
    {"springs", "friction", kS, k3, Q::kForce, "friction force on the structure, ground axes",
     [](const SampleContext& c, double* o) {
       for (const SpringState& sp : c.state.h.springs) Put3(sp.friction_W, o);
     }},
    {"springs", "in_contact", kS, k1, Q::kOne, "1 in contact, 0 not",
     [](const SampleContext& c, double* o) {
       for (const SpringState& sp : c.state.h.springs) *o++ = sp.in_contact ? 1.0 : 0.0;
     }},
    {"springs", "CE", kS, k1, Q::kEnergy,
     "contact energy of the spring: crush work and the energy stored in its stick spring",
     [](const SampleContext& c, double* o) {
       for (int k = 0; k < c.model.nspring; ++k) *o++ = SpringContactEnergy(c.model, k, c.state.h.springs[k]);
     }},
    {"springs", "DE", kS, k1, Q::kEnergy, "damping work of the spring (axial and tangential dampers)",
     [](const SampleContext& c, double* o) {
       for (const SpringState& sp : c.state.h.springs) *o++ = sp.damping_work;
     }},
    {"springs", "FE", kS, k1, Q::kEnergy, "friction work of the spring",
     [](const SampleContext& c, double* o) {
       for (const SpringState& sp : c.state.h.springs) *o++ = sp.friction_work;
     }},
    // --- oleo struts (gear.h, docs/gear-and-aero.md): springs of type oleo ---
    {"springs", "stroke", kS, k1, Q::kLength,
     "strut stroke s (compression from fully extended); models with oleo struts only, NaN for "
     "crush springs",
     StrutValue<&GearState::stroke>, true, HasStruts},
    {"springs", "stroke_rate", kS, k1, Q::kVelocity,
     "strut stroke rate ds/dt, compression +; NaN for crush springs",
     StrutValue<&GearState::stroke_rate>, true, HasStruts},
    {"springs", "tire_deflection", kS, k1, Q::kLength,
     "tire deflection below the strut (0 for a rigid wheel); NaN for crush springs",
     StrutValue<&GearState::tire_deflection>, true, HasStruts},
    {"springs", "gas_force", kS, k1, Q::kForce,
     "strut gas spring load A_p (p - p_atm), compression +; NaN for crush springs",
     StrutValue<&GearState::gas_force>, true, HasStruts},
    {"springs", "orifice_force", kS, k1, Q::kForce,
     "strut orifice damping load, along the stroke rate; NaN for crush springs",
     StrutValue<&GearState::orifice_force>, true, HasStruts},
    {"springs", "seal_force", kS, k1, Q::kForce,
     "strut seal friction load, along the stroke rate; NaN for crush springs",
     StrutValue<&GearState::seal_force>, true, HasStruts},
    {"springs", "stop_force", kS, k1, Q::kForce,
     "strut bottoming stop load beyond the full stroke; NaN for crush springs",
     StrutValue<&GearState::stop_force>, true, HasStruts},
    // --- occupants, volumes ---
    {"occupants", "dri", kO, k1, Q::kOne,
     "spinal DRI = w^2 delta / g (w = 52.9 rad/s, zeta = 0.224), + = compression, at the "
     "integration step",
     [](const SampleContext& c, double* o) {
       for (double d : c.mon.dri) *o++ = d;
     }},
    {"volumes", "size", kV, k1, Q::kVolume, "occupiable volume (area of a planar cabin outline)",
     [](const SampleContext& c, double* o) {
       for (double v : c.mon.volume) *o++ = v;
     }},
    {"watches", "penetration", kW, k1, Q::kLength,
     "depth of the watched mass or node inside its volume, 0 outside",
     [](const SampleContext& c, double* o) {
       for (double d : c.mon.penetration) *o++ = d;
     }},
    // --- whole vehicle ---
    {"cg", "position", kN, k3, Q::kLength, "c.g. of the non-fixed masses, ground axes",
     [](const SampleContext& c, double* o) {
       Vec3 p, v;
       c.mon.CgMotion(c.model, c.state, &p, &v);
       Put3(p, o);
     }},
    {"cg", "velocity", kN, k3, Q::kVelocity,
     "vehicle velocity from translational momentum P / M (KRASH's momentum velocity), ground axes",
     [](const SampleContext& c, double* o) {
       Vec3 p, v;
       c.mon.CgMotion(c.model, c.state, &p, &v);
       Put3(v, o);
     }},
    {"cg", "acceleration", kN, k3, Q::kAcceleration,
     "kinematic c.g. acceleration, ground axes (includes gravity)",
     [](const SampleContext& c, double* o) { Put3(c.mon.cg_a, o); }},
    {"cg", "force", kN, k3, Q::kForce,
     "resultant external force on the structure except gravity, sum m (a - g), ground axes",
     [](const SampleContext& c, double* o) { Put3(c.mon.cg_force, o); }},
    {"energy", "KE", kN, k1, Q::kEnergy, "kinetic energy", EnergyTotal<&EnergyTotals::KE>},
    {"energy", "PE", kN, k1, Q::kEnergy, "gravitational potential energy", EnergyTotal<&EnergyTotals::PE>},
    {"energy", "SE", kN, k1, Q::kEnergy, "beam strain work", EnergyTotal<&EnergyTotals::SE>},
    {"energy", "DE", kN, k1, Q::kEnergy, "damping work of beams and springs", EnergyTotal<&EnergyTotals::DE>},
    {"energy", "CE", kN, k1, Q::kEnergy, "spring crush work", EnergyTotal<&EnergyTotals::CE>},
    {"energy", "FE", kN, k1, Q::kEnergy, "spring friction work", EnergyTotal<&EnergyTotals::FE>},
    {"energy", "EW", kN, k1, Q::kEnergy, "external work (prescribed motion, lift, loads)",
     EnergyTotal<&EnergyTotals::EW>},
    {"energy", "total", kN, k1, Q::kEnergy, "E_TOT = KE + PE + SE + DE + CE + FE - EW",
     EnergyTotal<&EnergyTotals::total>},
};

}  // namespace

const char* EntityGroup(Entity e) {
  switch (e) {
    case Entity::kMass: return "masses";
    case Entity::kBeam: return "beams";
    case Entity::kSpring: return "springs";
    case Entity::kOccupant: return "occupants";
    case Entity::kVolume: return "volumes";
    case Entity::kWatch: return "watches";
    case Entity::kNone: break;
  }
  return "";
}

const char* EntityDimension(Entity e) {
  switch (e) {
    case Entity::kMass: return "mass";
    case Entity::kBeam: return "beam";
    case Entity::kSpring: return "spring";
    case Entity::kOccupant: return "occupant";
    case Entity::kVolume: return "volume";
    case Entity::kWatch: return "watch";
    case Entity::kNone: break;
  }
  return "";
}

int EntityCount(const Model& m, Entity e) {
  switch (e) {
    case Entity::kMass: return m.nmass;
    case Entity::kBeam: return m.nbeam;
    case Entity::kSpring: return m.nspring;
    case Entity::kOccupant: return m.aux.noccupant;
    case Entity::kVolume: return m.aux.nvolume;
    case Entity::kWatch: return static_cast<int>(m.aux.volume_watch.size());
    case Entity::kNone: break;
  }
  return 1;
}

std::string EntityId(const Model& m, Entity e, int i) {
  switch (e) {
    case Entity::kMass: return m.mass_id[i];
    case Entity::kBeam: return m.beam_id[i];
    case Entity::kSpring: return m.spring_id[i];
    case Entity::kOccupant: return m.aux.occupant_id[i];
    case Entity::kVolume: return m.aux.volume_id[i];
    case Entity::kWatch: {
      int v = 0;
      while (v + 1 < m.aux.nvolume && m.aux.volume_watch_begin[v + 1] <= i) ++v;
      return m.aux.volume_id[v] + ":" + m.aux.volume_watch_id[i];
    }
    case Entity::kNone: break;
  }
  return "";
}

int ComponentCount(Components c) { return c == Components::kScalar ? 1 : c == Components::kXyz ? 3 : 6; }

const char* ComponentScale(Components c) {
  return c == Components::kScalar ? "" : c == Components::kXyz ? "xyz" : "dof6";
}

std::string QuantityUnits(const Model& m, Quantity q) {
  const UnitSystem& u = m.units;
  switch (q) {
    case Quantity::kOne: return "1";
    case Quantity::kTime: return "s";
    case Quantity::kG: return "g";
    case Quantity::kLength: return u.length;
    case Quantity::kVelocity: return u.length + "/s";
    case Quantity::kAcceleration: return u.length + "/s^2";
    case Quantity::kForce: return u.force;
    case Quantity::kMoment: return u.moment;
    case Quantity::kEnergy: return u.energy;
    case Quantity::kStress: return u.stress;
    case Quantity::kMass: return u.mass;
    case Quantity::kDegrees: return "deg";
    case Quantity::kAngularVelocity: return "rad/s";
    case Quantity::kAngularAcceleration: return "rad/s^2";
    case Quantity::kDeflection: return u.length + "|rad";
    case Quantity::kVolume: {
      bool planar = false, solid = false;
      for (VolumeShape::Kind k : m.aux.volume_kind)
        (k == VolumeShape::Kind::kPolygon ? planar : solid) = true;
      if (planar && !solid) return u.length + "^2";
      if (planar) return u.length + "^3|" + u.length + "^2";
      return u.length + "^3";
    }
  }
  return "";
}

std::span<const ChannelDef> ChannelTable() { return kChannels; }

std::vector<ChannelInfo> DescribeChannels(const Model& m) {
  std::vector<ChannelInfo> out;
  int64_t offset = 1;  // row[0] is the time
  for (const ChannelDef& d : kChannels) {
    const int count = EntityCount(m, d.entity);
    if (count == 0 || (d.present && !d.present(m))) continue;
    ChannelInfo c;
    c.def = &d;
    c.path = std::string(d.group) + "/" + d.name;
    c.entity = d.entity;
    c.count = count;
    c.width = ComponentCount(d.components);
    c.units = QuantityUnits(m, d.quantity);
    c.description = d.description;
    if (d.sample) {
      c.offset = offset;
      offset += c.values();
    }
    out.push_back(std::move(c));
  }
  return out;
}

int64_t ChannelRowWidth(const std::vector<ChannelInfo>& channels) {
  int64_t width = 1;
  for (const ChannelInfo& c : channels)
    if (!c.post_run()) width = std::max(width, c.offset + c.values());
  return width;
}

void SampleChannels(const Model& m, const State& s, const Workspace& ws, const Monitors& mon,
                    const std::vector<ChannelInfo>& channels, double* row, SampleScratch* scratch) {
  SampleScratch local;
  if (!scratch) scratch = &local;
  // Each beam's history and stresses once per output step, for all the beam
  // channels.
  scratch->beams.resize(m.nbeam);
  scratch->stresses.resize(m.nbeam);
  for (int b = 0; b < m.nbeam; ++b) {
    scratch->beams[b] = GetBeamHistory(m, s.h, b);
    scratch->stresses[b] = BeamStresses(m, b, scratch->beams[b].g);
  }
  const SampleContext ctx{m, s, ws, mon, scratch->beams.data(), scratch->stresses.data()};
  row[0] = s.t;
  for (const ChannelInfo& c : channels)
    if (!c.post_run()) c.def->sample(ctx, row + c.offset);
}

std::string PathName(const std::string& id) {
  if (id == ".") return "%2E";
  if (id == "..") return "%2E%2E";
  if (id.find_first_of("%/") == std::string::npos) return id;
  std::string out;
  for (char ch : id) {
    if (ch == '%') out += "%25";
    else if (ch == '/') out += "%2F";
    else out += ch;
  }
  return out;
}

std::string UnescapePathName(const std::string& name) {
  if (name == "%2E") return ".";
  if (name == "%2E%2E") return "..";
  std::string out;
  for (size_t k = 0; k < name.size(); ++k) {
    if (name[k] == '%' && name.compare(k, 3, "%25") == 0) out += '%', k += 2;
    else if (name[k] == '%' && name.compare(k, 3, "%2F") == 0) out += '/', k += 2;
    else out += name[k];
  }
  return out;
}

}  // namespace openkrash
