// Aerodynamic surfaces: spec.aero -> model.aero (aero.h), validated.
#include <cmath>

#include "engine/compile.h"

namespace openkrash {

void CompileAero(const ModelSpec& spec, Model& m, Diagnostics& d) {
  const UnitSystem& u = m.units;
  for (const AeroSpec& as : spec.aero) {
    const std::string& p = as.path;
    AeroSurface a;
    if (as.at.empty()) d.Error(p + "/at", "missing at (a mass id, or [[mass id, fraction], ...])");
    double sum = 0;
    for (size_t k = 0; k < as.at.size(); ++k) {
      const auto& [id, f] = as.at[k];
      const std::string kp = as.at.size() == 1 && f == 1.0 ? p + "/at" : p + "/at/" + std::to_string(k);
      int mi = -1;
      for (int i = 0; i < m.nmass; ++i)
        if (m.mass_id[i] == id) mi = i;
      if (mi < 0) d.Error(kp, "unknown mass \"" + id + "\"");
      if (!std::isfinite(f) || f < 0) d.Error(kp, "fraction must be >= 0, got " + FormatValue(f));
      if (k == 0) a.ref_mass = mi;
      a.mass.push_back(std::max(mi, 0));
      a.fraction.push_back(f);
      sum += f;
    }
    if (!as.at.empty() && std::abs(sum - 1.0) > 1e-9)
      d.Error(p + "/at", "the fractions must add up to 1, got " + FormatValue(sum));
    // Sea-level standard air (1.225 kg/m³) in the model's units by default.
    a.rho = as.air_density.value_or(1.225 * u.to_m * u.to_m * u.to_m / u.to_kg);
    if (!std::isfinite(a.rho) || a.rho <= 0)
      d.Error(p + "/air_density", "must be > 0, got " + FormatValue(a.rho));
    if (!as.reference_area) d.Error(p + "/reference_area", "missing reference_area");
    else if (!std::isfinite(*as.reference_area) || *as.reference_area <= 0)
      d.Error(p + "/reference_area", "must be > 0, got " + FormatValue(*as.reference_area));
    else a.area = *as.reference_area;
    const bool moments = as.Cm0 != 0 || as.Cm_alpha != 0 || as.Cm_q != 0;
    if (as.reference_chord) {
      if (!std::isfinite(*as.reference_chord) || *as.reference_chord <= 0)
        d.Error(p + "/reference_chord", "must be > 0, got " + FormatValue(*as.reference_chord));
      else a.chord = *as.reference_chord;
    } else if (moments) {
      d.Error(p + "/reference_chord", "missing reference_chord (the pitching moment needs it)");
    }
    for (double c : {as.CL0, as.CL_alpha, as.CD0, as.CD_alpha2, as.Cm0, as.Cm_alpha, as.Cm_q})
      if (!std::isfinite(c)) d.Error(p, "coefficients must be finite");
    if (as.CD0 < 0) d.Error(p + "/CD0", "must be >= 0 (drag opposes the motion), got " + FormatValue(as.CD0));
    if (as.CD_alpha2 < 0)
      d.Error(p + "/CD_alpha2", "must be >= 0 (drag opposes the motion), got " + FormatValue(as.CD_alpha2));
    a.CL0 = as.CL0, a.CL_alpha = as.CL_alpha, a.CD0 = as.CD0, a.CD_alpha2 = as.CD_alpha2;
    a.Cm0 = as.Cm0, a.Cm_alpha = as.Cm_alpha, a.Cm_q = as.Cm_q;
    if (a.ref_mass >= 0) m.aero.push_back(std::move(a));
  }
}

}  // namespace openkrash
