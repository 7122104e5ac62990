#include "engine/compile_warnings.h"

#include <algorithm>

#include "engine/diagnostics.h"

namespace openkrash {
namespace {

// The largest crush a curve's author wrote down: the last deflection of a
// table, or the deflection parameters of a standard curve (docs/curves.md);
// 0 when there is none (a linear spring, an unknown id, a pair).
double CrushReach(const ModelSpec& spec, const std::string& curve_id) {
  if (curve_id.empty()) return 0;
  for (const CurveSpec& c : spec.curves) {
    if (c.id != curve_id) continue;
    double reach = 0;
    if (c.type == "load_deflection") {
      for (const auto& p : c.points) reach = std::max(reach, p[0]);
    } else {
      for (const char* key : {"d_dense", "d_soft", "gap"})
        if (auto it = c.params.find(key); it != c.params.end()) reach = std::max(reach, it->second);
    }
    return reach;
  }
  return 0;
}

}  // namespace

void AddInputWarnings(const ModelSpec& spec, Model* model) {
  Model& m = *model;
  const std::string& len = m.units.length;
  if (spec.initial.height && *spec.initial.height < 0) {
    m.warnings.push_back(spec.initial.path + "/height = " + FormatValue(*spec.initial.height) + " " + len +
                         ": the lowest " + (spec.initial.height_of.empty() ? "spring tip" : "point") +
                         " starts " + FormatValue(-*spec.initial.height) + " " + len +
                         " inside the ground and is pushed out from the first step");
  }
  // Springs compile in file order, one model spring per spec spring.
  for (size_t s = 0; s < spec.springs.size() && s < m.spring_length.size(); ++s) {
    const SpringSpec& ss = spec.springs[s];
    const double reach = CrushReach(spec, ss.crush);
    const double length = m.spring_length[s];
    if (reach > length) {
      m.warnings.push_back(ss.path + ": spring \"" + ss.id + "\": its crush curve \"" + ss.crush + "\" runs to " +
                           FormatValue(reach) + " " + len + ", beyond the spring's length " + FormatValue(length) +
                           " " + len + " (a crush longer than the spring carries its attachment through the ground)");
    }
  }
}

}  // namespace openkrash
