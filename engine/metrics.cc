// The metric tables (metrics.h): every scalar a run reports, one row each.
// Getters read what Monitors::Finish computed, the final state and the
// model; they change nothing.
#include "engine/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "engine/beam.h"
#include "engine/simulation.h"

namespace openkrash {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Q = Quantity;
using C = const MetricContext&;
constexpr Entity kM = Entity::kMass, kB = Entity::kBeam, kS = Entity::kSpring,
                 kO = Entity::kOccupant, kV = Entity::kVolume, kW = Entity::kWatch;

// Risk band of SpinalInjuryRiskBand as an index: 0 "< 0.5 %", 1 "0.5-5 %",
// 2 "5-50 %", 3 "> 50 %".
double RiskBandIndex(double dri) {
  const char* b = SpinalInjuryRiskBand(dri);
  if (std::strcmp(b, "< 0.5 %") == 0) return 0;
  if (std::strcmp(b, "0.5-5 %") == 0) return 1;
  if (std::strcmp(b, "5-50 %") == 0) return 2;
  return 3;
}

// Energy partition as fractions of the initial KE (of the energy put in
// when the run starts at rest). Gravity's work shows as a negative PE share,
// external work as a negative EW share, the integrator's loss as the drift
// share; the shares sum to 1.
double EnergyScale(C c) { return std::max(c.mon.energy_in_max, 1e-300); }
double EnergyBase(C c) {
  return c.mon.energy0.KE > 1e-12 * EnergyScale(c) ? c.mon.energy0.KE : EnergyScale(c);
}
double Drift(C c) { return c.mon.energy_last.total - c.mon.energy0.total; }
template <double EnergyTotals::*F>
double Share(C c) {
  return (c.mon.energy_last.*F - c.mon.energy0.*F) / EnergyBase(c);
}

// The largest of an entity metric over the entities where `use` holds (0
// when none).
template <class F, class U>
double MaxOver(int n, F value, U use) {
  double best = 0;
  for (int i = 0; i < n; ++i)
    if (use(i)) best = std::max(best, value(i));
  return best;
}

double CfcPeak(C c, int i) {
  const int slot = c.mon.mass_record[i];
  return slot < 0 ? kNaN : c.mon.peak_cfc_g[slot];
}

bool HasHic(C c, int o) { return c.model.aux.occupant_hic[o]; }
bool HasHead(C c, int o) { return c.model.aux.occupant_head[o] >= 0; }

BeamState Beam(C c, int b) { return GetBeamHistory(c.model, c.state.h, b); }

// Strut metrics (gear.h): the strut's value, NaN for a crush spring.
bool HasStruts(const Model& m) { return !m.gear.empty(); }
template <double GearState::*F>
double StrutMetric(C c, int k) {
  return c.model.spring_gear[k] >= 0 ? c.state.h.springs[k].gear.*F : kNaN;
}

const RunMetricDef kRunMetrics[] = {
    {"t_reached", Q::kTime, "time the run reached", [](C c) { return c.state.t; }},
    // Every value of a half model is the half's (docs/gear-and-aero.md,
    // "Half models").
    {"half_model", Q::kOne,
     "1: a half model about y = 0 (\"symmetry\": \"y=0\"), every value the half's as modelled, "
     "not doubled; half models only",
     [](C) { return 1.0; }, [](const Model& m) { return m.half_model; }},
    {"steps", Q::kOne, "integration steps taken", [](C c) { return double(c.state.step); }},
    {"dt", Q::kTime, "integration step", [](C c) { return c.model.dt; }},
    {"dt_stable", Q::kTime, "stable step estimate at t = 0 (openkrash check)",
     [](C c) { return c.model.dt_stable; }},
    {"energy_initial_KE", Q::kEnergy, "kinetic energy at t = 0", [](C c) { return c.mon.energy0.KE; }},
    {"energy_drift", Q::kEnergy, "E_TOT(end) - E_TOT(0)", [](C c) { return Drift(c); }},
    {"energy_drift_ratio", Q::kOne, "energy_drift / the largest energy put in so far",
     [](C c) { return Drift(c) / EnergyScale(c); }},
    {"energy_drift_max_ratio", Q::kOne, "largest |E_TOT - E_TOT(0)| / the largest energy put in",
     [](C c) { return c.mon.drift_max / EnergyScale(c); }},
    {"energy_final_KE", Q::kEnergy, "KE at the end", [](C c) { return c.mon.energy_last.KE; }},
    {"energy_final_SE", Q::kEnergy, "SE at the end", [](C c) { return c.mon.energy_last.SE; }},
    {"energy_final_DE", Q::kEnergy, "DE at the end", [](C c) { return c.mon.energy_last.DE; }},
    {"energy_final_CE", Q::kEnergy, "CE at the end", [](C c) { return c.mon.energy_last.CE; }},
    {"energy_final_FE", Q::kEnergy, "FE at the end", [](C c) { return c.mon.energy_last.FE; }},
    {"energy_final_EW", Q::kEnergy, "EW at the end", [](C c) { return c.mon.energy_last.EW; }},
    {"energy_fraction_base", Q::kEnergy,
     "the energy the fractions divide by: the initial KE, or the energy put in when starting at rest",
     [](C c) { return EnergyBase(c); }},
    {"energy_fraction_KE_final", Q::kOne, "KE at the end / base",
     [](C c) { return c.mon.energy_last.KE / EnergyBase(c); }},
    {"energy_fraction_PE", Q::kOne, "change of PE / base (gravity's work is negative)",
     Share<&EnergyTotals::PE>},
    {"energy_fraction_SE", Q::kOne, "change of SE / base", Share<&EnergyTotals::SE>},
    {"energy_fraction_DE", Q::kOne, "change of DE / base", Share<&EnergyTotals::DE>},
    {"energy_fraction_CE", Q::kOne, "change of CE / base", Share<&EnergyTotals::CE>},
    {"energy_fraction_FE", Q::kOne, "change of FE / base", Share<&EnergyTotals::FE>},
    {"energy_fraction_EW", Q::kOne, "-(change of EW) / base",
     [](C c) { return -Share<&EnergyTotals::EW>(c); }},
    {"energy_fraction_drift", Q::kOne, "-energy_drift / base (the integrator's loss); the shares sum to 1",
     [](C c) { return -Drift(c) / EnergyBase(c); }},
    {"peak_accel_g", Q::kG, "largest raw accelerometer peak of any mass",
     [](C c) {
       return MaxOver(c.model.nmass, [&](int i) { return c.mon.peak_accel_g[i]; }, [](int) { return true; });
     }},
    {"floor_g_max", Q::kG,
     "largest CFC-filtered accelerometer peak of the floor and seat masses (the floor_g_max "
     "criterion; the lag-filtered peak when the CFC filter could not be applied)",
     [](C c) {
       return MaxOver(c.model.nmass, [&](int i) { return c.mon.peak_cfc_g[c.mon.mass_record[i]]; },
                      [&](int i) { return c.model.mass_role[i] != MassRole::kOther && c.mon.mass_record[i] >= 0; });
     }},
    {"floor_g_raw_max", Q::kG, "largest raw accelerometer peak of the floor and seat masses",
     [](C c) {
       return MaxOver(c.model.nmass, [&](int i) { return c.mon.peak_accel_g[i]; },
                      [&](int i) { return c.model.mass_role[i] != MassRole::kOther; });
     }},
    {"filter_cfc", Q::kOne, "CFC class of run.filter", [](C c) { return double(c.model.filter_cfc); }},
    {"filter_cfc_applied", Q::kOne, "1 if the CFC filter ran, 0 if it could not (dt too coarse)",
     [](C c) { return c.mon.cfc_applied ? 1.0 : 0.0; }},
    {"cg/mass", Q::kMass, "mass of the non-fixed masses", [](C c) { return c.mon.cg_mass; }},
    {"cg/peak_accel_g", Q::kG, "peak of |sum m (a - g)| / (M g), the whole-vehicle load factor",
     [](C c) { return c.mon.cg_peak_g; }},
    {"cg/peak_accel_t", Q::kTime, "time of cg/peak_accel_g", [](C c) { return c.mon.cg_peak_t; }},
    {"cg/speed_final", Q::kVelocity, "|momentum velocity| at the end",
     [](C c) {
       Vec3 p, v;
       c.mon.CgMotion(c.model, c.state, &p, &v);
       return v.norm();
     }},
    {"dri_max", Q::kOne, "largest spinal DRI of any occupant (the dri_max criterion)",
     [](C c) {
       return MaxOver(c.model.aux.noccupant, [&](int o) { return c.mon.dri_max[o]; }, [](int) { return true; });
     }},
    {"hic15_max", Q::kOne, "largest HIC15 of any occupant (seat resultant or head strike)",
     [](C c) {
       return std::max(MaxOver(c.model.aux.noccupant, [&](int o) { return c.mon.hic15[o].hic; },
                               [&](int o) { return HasHic(c, o); }),
                       MaxOver(c.model.aux.noccupant, [&](int o) { return c.mon.head_hic15[o].hic; },
                               [&](int o) { return HasHead(c, o); }));
     }},
    {"hic36_max", Q::kOne, "largest HIC36 of any occupant (the hic_max criterion)",
     [](C c) {
       return std::max(MaxOver(c.model.aux.noccupant, [&](int o) { return c.mon.hic36[o].hic; },
                               [&](int o) { return HasHic(c, o); }),
                       MaxOver(c.model.aux.noccupant, [&](int o) { return c.mon.head_hic36[o].hic; },
                               [&](int o) { return HasHead(c, o); }));
     }},
    {"si_max", Q::kOne, "largest Gadd severity index of any occupant",
     [](C c) {
       return std::max(MaxOver(c.model.aux.noccupant, [&](int o) { return c.mon.si[o]; },
                               [&](int o) { return HasHic(c, o); }),
                       MaxOver(c.model.aux.noccupant, [&](int o) { return c.mon.head_si[o]; },
                               [&](int o) { return HasHead(c, o); }));
     }},
    {"volume_loss_max", Q::kOne, "largest fraction of an occupiable volume lost (the volume_loss_max criterion)",
     [](C c) {
       double best = 0;
       for (int v = 0; v < c.model.aux.nvolume; ++v) {
         const double v0 = c.mon.volume0[v];
         if (v0 > 0) best = std::max(best, std::clamp(1.0 - c.mon.volume_min[v] / v0, 0.0, 1.0));
       }
       return best;
     }},
    {"penetration_max", Q::kLength, "deepest penetration of any watched point into its volume",
     [](C c) {
       double best = 0;
       for (double d : c.mon.penetration_max) best = std::max(best, d);
       return best;
     }},
    {"ruptures", Q::kOne, "beams ruptured",
     [](C c) {
       int n = 0;
       for (int b = 0; b < c.model.nbeam; ++b) n += Beam(c, b).ruptured;
       return double(n);
     }},
    {"first_rupture_t", Q::kTime, "time of the first rupture (NaN if none)",
     [](C c) {
       double first = kNaN;
       for (int b = 0; b < c.model.nbeam; ++b) {
         const BeamState h = Beam(c, b);
         if (h.ruptured && !(first <= h.ruptured_at)) first = h.ruptured_at;
       }
       return first;
     }},
};

const EntityMetricDef kEntityMetrics[] = {
    // --- masses ---
    {kM, "peak_accel_g", Q::kG, "peak of the raw accelerometer magnitude",
     [](C c, int i) { return c.mon.peak_accel_g[i]; }},
    {kM, "peak_accel_t", Q::kTime, "time of peak_accel_g", [](C c, int i) { return c.mon.peak_accel_t[i]; }},
    {kM, "peak_accel_lag_g", Q::kG, "peak of the lag-filtered reading (acceleration_filtered)",
     [](C c, int i) { return c.mon.peak_lag_g[i]; }},
    {kM, "peak_accel_lag_t", Q::kTime, "time of peak_accel_lag_g", [](C c, int i) { return c.mon.peak_lag_t[i]; }},
    {kM, "peak_accel_filtered_g", Q::kG,
     "peak of the CFC-filtered reading (accelerometer_cfc); NaN for masses not recorded (role other, "
     "no occupant)",
     CfcPeak, nullptr, true},
    {kM, "peak_accel_filtered_t", Q::kTime, "time of peak_accel_filtered_g (NaN when that is NaN)",
     [](C c, int i) {
       const int slot = c.mon.mass_record[i];
       return slot < 0 ? kNaN : c.mon.peak_cfc_t[slot];
     },
     nullptr, true},
    // --- beams ---
    {kB, "peak_axial", Q::kForce, "largest |axial load| over every step",
     [](C c, int b) { return Beam(c, b).peak_axial; }},
    {kB, "peak_moment", Q::kMoment, "largest bending moment magnitude at either end over every step",
     [](C c, int b) { return std::sqrt(Beam(c, b).peak_moment2); }},
    {kB, "ruptured_at", Q::kTime, "time of rupture; NaN if intact",
     [](C c, int b) {
       const BeamState h = Beam(c, b);
       return h.ruptured ? h.ruptured_at : kNaN;
     },
     nullptr, true},
    {kB, "rupture_cause", Q::kOne,
     "\"deflection x\" ... \"deflection rz\" or \"load interaction curve K\"; empty if intact", nullptr,
     [](C c, int b) -> std::string {
       const BeamState h = Beam(c, b);
       if (!h.ruptured) return "";
       if (h.rupture_cause >= kRuptureLic)
         return "load interaction curve " + std::to_string(h.rupture_cause - kRuptureLic);
       return std::string("deflection ") + DirectionName(h.rupture_cause - kRuptureDeflection);
     }},
    // --- springs ---
    {kS, "max_crush", Q::kLength, "largest crush", [](C c, int k) { return c.state.h.springs[k].crush.d_max; }},
    {kS, "permanent_crush_final", Q::kLength, "permanent crush at the end",
     [](C c, int k) { return c.state.h.springs[k].crush.d_perm; }},
    {kS, "peak_force", Q::kForce, "largest |axial load| over every step",
     [](C c, int k) { return c.mon.peak_spring_force[k]; }},
    // --- oleo struts (gear.h): springs of type oleo, NaN for crush springs ---
    {kS, "max_stroke", Q::kLength,
     "largest strut stroke; models with oleo struts only, NaN for crush springs",
     StrutMetric<&GearState::max_stroke>, nullptr, true, HasStruts},
    {kS, "gas_energy", Q::kEnergy,
     "work stored in the strut's gas spring at the end (in its CE); NaN for crush springs",
     StrutMetric<&GearState::gas_work>, nullptr, true, HasStruts},
    {kS, "stop_energy", Q::kEnergy,
     "work stored in the strut's bottoming stop at the end (in its CE); NaN for crush springs",
     StrutMetric<&GearState::stop_work>, nullptr, true, HasStruts},
    {kS, "tire_energy", Q::kEnergy,
     "work stored in the strut's tire at the end (in its CE); NaN for crush springs",
     StrutMetric<&GearState::tire_work>, nullptr, true, HasStruts},
    {kS, "orifice_energy", Q::kEnergy,
     "work dissipated by the strut's orifice (in its DE); NaN for crush springs",
     StrutMetric<&GearState::orifice_work>, nullptr, true, HasStruts},
    {kS, "seal_energy", Q::kEnergy,
     "work dissipated by the strut's seal friction (in its DE); NaN for crush springs",
     StrutMetric<&GearState::seal_work>, nullptr, true, HasStruts},
    // --- occupants ---
    {kO, "dri_max", Q::kOne, "peak spinal DRI (compression)", [](C c, int o) { return c.mon.dri_max[o]; }},
    {kO, "dri_max_t", Q::kTime, "time of dri_max", [](C c, int o) { return c.mon.dri_t[o]; }},
    {kO, "dri_band", Q::kOne, "spinal injury risk band of dri_max: 0 < 0.5 %, 1 0.5-5 %, 2 5-50 %, 3 > 50 %",
     [](C c, int o) { return RiskBandIndex(c.mon.dri_max[o]); }},
    {kO, "dri_min", Q::kOne, "lowest DRI (extension)", [](C c, int o) { return c.mon.dri_min[o]; }},
    {kO, "dri_min_t", Q::kTime, "time of dri_min", [](C c, int o) { return c.mon.dri_tmin[o]; }},
    {kO, "brinkley_beta_low", Q::kOne, "Brinkley index beta at the low-risk limits",
     [](C c, int o) { return c.mon.brinkley[0][o].beta; }},
    {kO, "brinkley_beta_medium", Q::kOne, "Brinkley index beta at the medium-risk limits",
     [](C c, int o) { return c.mon.brinkley[1][o].beta; }},
    {kO, "brinkley_beta_high", Q::kOne, "Brinkley index beta at the high-risk limits",
     [](C c, int o) { return c.mon.brinkley[2][o].beta; }},
    {kO, "drx_max", Q::kOne, "Brinkley DRx, largest (eyeballs in)",
     [](C c, int o) { return c.mon.brinkley[0][o].dr_max[0]; }},
    {kO, "drx_min", Q::kOne, "Brinkley DRx, lowest", [](C c, int o) { return c.mon.brinkley[0][o].dr_min[0]; }},
    {kO, "dry_max", Q::kOne, "Brinkley DRy, largest", [](C c, int o) { return c.mon.brinkley[0][o].dr_max[1]; }},
    {kO, "dry_min", Q::kOne, "Brinkley DRy, lowest", [](C c, int o) { return c.mon.brinkley[0][o].dr_min[1]; }},
    {kO, "drz_max", Q::kOne, "Brinkley DRz, largest (eyeballs down)",
     [](C c, int o) { return c.mon.brinkley[0][o].dr_max[2]; }},
    {kO, "drz_min", Q::kOne, "Brinkley DRz, lowest", [](C c, int o) { return c.mon.brinkley[0][o].dr_min[2]; }},
    {kO, "hic15", Q::kOne, "HIC15 of the seat mass's resultant (exact over windows <= 15 ms); NaN without hic",
     [](C c, int o) { return HasHic(c, o) ? c.mon.hic15[o].hic : kNaN; }, nullptr, true},
    {kO, "hic15_t1", Q::kTime, "start of the HIC15 window", [](C c, int o) { return HasHic(c, o) ? c.mon.hic15[o].t1 : kNaN; }, nullptr, true},
    {kO, "hic15_t2", Q::kTime, "end of the HIC15 window", [](C c, int o) { return HasHic(c, o) ? c.mon.hic15[o].t2 : kNaN; }, nullptr, true},
    {kO, "hic36", Q::kOne, "HIC36 (windows <= 36 ms); NaN without hic",
     [](C c, int o) { return HasHic(c, o) ? c.mon.hic36[o].hic : kNaN; }, nullptr, true},
    {kO, "hic36_t1", Q::kTime, "start of the HIC36 window", [](C c, int o) { return HasHic(c, o) ? c.mon.hic36[o].t1 : kNaN; }, nullptr, true},
    {kO, "hic36_t2", Q::kTime, "end of the HIC36 window", [](C c, int o) { return HasHic(c, o) ? c.mon.hic36[o].t2 : kNaN; }, nullptr, true},
    {kO, "si", Q::kOne, "Gadd severity index, integral of |a/g|^2.5 dt; NaN without hic",
     [](C c, int o) { return HasHic(c, o) ? c.mon.si[o] : kNaN; }, nullptr, true},
    {kO, "head_strike_ok", Q::kOne, "1 if the head strike was computed, 0 if it failed; NaN without head_impact",
     [](C c, int o) { return HasHead(c, o) ? (c.mon.head_ok[o] ? 1.0 : 0.0) : kNaN; }, nullptr, true},
    {kO, "head_strike_hic15", Q::kOne, "HIC15 of the head strike; NaN without head_impact",
     [](C c, int o) { return HasHead(c, o) ? c.mon.head_hic15[o].hic : kNaN; }, nullptr, true},
    {kO, "head_strike_hic36", Q::kOne, "HIC36 of the head strike; NaN without head_impact",
     [](C c, int o) { return HasHead(c, o) ? c.mon.head_hic36[o].hic : kNaN; }, nullptr, true},
    {kO, "head_strike_si", Q::kOne, "severity index of the head strike; NaN without head_impact",
     [](C c, int o) { return HasHead(c, o) ? c.mon.head_si[o] : kNaN; }, nullptr, true},
    {kO, "head_strike_peak_g", Q::kG, "peak head deceleration of the strike; NaN without head_impact",
     [](C c, int o) { return HasHead(c, o) ? c.mon.head_peak_g[o] : kNaN; }, nullptr, true},
    // --- volumes and their watched points ---
    {kV, "shape", Q::kOne, "\"outline\" (planar: volume is an area), \"hexahedron\" or \"hull\"", nullptr,
     [](C c, int v) -> std::string {
       switch (c.model.aux.volume_kind[v]) {
         case VolumeShape::Kind::kPolygon: return "outline";
         case VolumeShape::Kind::kHexahedron: return "hexahedron";
         case VolumeShape::Kind::kHull: return "hull";
       }
       return "";
     }},
    {kV, "volume_initial", Q::kVolume, "volume at t = 0", [](C c, int v) { return c.mon.volume0[v]; }},
    {kV, "volume_min", Q::kVolume, "smallest volume", [](C c, int v) { return c.mon.volume_min[v]; }},
    {kV, "volume_loss", Q::kOne, "1 - volume_min / volume_initial, clamped to [0, 1]",
     [](C c, int v) {
       const double v0 = c.mon.volume0[v];
       return v0 > 0 ? std::clamp(1.0 - c.mon.volume_min[v] / v0, 0.0, 1.0) : 0.0;
     }},
    {kV, "volume_loss_t", Q::kTime, "time of volume_min", [](C c, int v) { return c.mon.volume_min_t[v]; }},
    {kV, "penetration_max", Q::kLength, "deepest penetration of any of its watched points",
     [](C c, int v) {
       double best = 0;
       for (int w = c.model.aux.volume_watch_begin[v]; w < c.model.aux.volume_watch_begin[v + 1]; ++w)
         best = std::max(best, c.mon.penetration_max[w]);
       return best;
     }},
    {kV, "penetration_t", Q::kTime, "time of penetration_max",
     [](C c, int v) {
       double best = 0, t = 0;
       for (int w = c.model.aux.volume_watch_begin[v]; w < c.model.aux.volume_watch_begin[v + 1]; ++w)
         if (c.mon.penetration_max[w] > best) best = c.mon.penetration_max[w], t = c.mon.penetration_t[w];
       return t;
     }},
    {kW, "penetration_max", Q::kLength, "deepest penetration of the watched point",
     [](C c, int w) { return c.mon.penetration_max[w]; }},
    {kW, "penetration_t", Q::kTime, "time of penetration_max", [](C c, int w) { return c.mon.penetration_t[w]; }},
};

}  // namespace

std::span<const RunMetricDef> RunMetricTable() { return kRunMetrics; }
std::span<const EntityMetricDef> EntityMetricTable() { return kEntityMetrics; }

void CollectMetrics(const Model& m, const State& s, const Monitors& mon, RunSummary* out) {
  const MetricContext c{m, s, mon};
  // Numbers the run reports are finite: a diverged state reports 0 rather
  // than NaN, except where NaN is documented as "none" (first_rupture_t).
  for (const RunMetricDef& d : kRunMetrics) {
    if (d.present && !d.present(m)) continue;
    double v = d.get(c);
    if (!std::isfinite(v) && std::strcmp(d.name, "first_rupture_t") != 0) v = 0;
    out->metrics.push_back({d.name, v, QuantityUnits(m, d.quantity), d.description});
  }
  for (int e = 0; e < kEntityKinds; ++e) {
    const Entity kind = static_cast<Entity>(e);
    const int n = EntityCount(m, kind);
    out->names[e].clear();
    for (int i = 0; i < n; ++i) out->names[e].push_back(PathName(EntityId(m, kind, i)));
  }
  for (const EntityMetricDef& d : kEntityMetrics) {
    const int n = EntityCount(m, d.entity);
    if (n == 0 || (d.present && !d.present(m))) continue;
    if (d.text) {
      RunSummary::EntityText t{d.entity, d.name, d.description, {}};
      for (int i = 0; i < n; ++i) t.values.push_back(d.text(c, i));
      out->entity_texts.push_back(std::move(t));
      continue;
    }
    RunSummary::EntityMetric em{d.entity, d.name, QuantityUnits(m, d.quantity), d.description, {},
                                d.nan_if_absent};
    em.values.reserve(n);
    for (int i = 0; i < n; ++i) em.values.push_back(d.get(c, i));
    out->entity_metrics.push_back(std::move(em));
  }
}

}  // namespace openkrash
