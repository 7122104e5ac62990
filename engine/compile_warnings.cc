#include "engine/compile_warnings.h"

#include <map>

#include "engine/channels.h"
#include "engine/diagnostics.h"

namespace openkrash {

void AddInputWarnings(const ModelSpec& spec, Model* model) {
  Model& m = *model;
  const std::string& len = m.units.length;
  if (spec.initial.height && *spec.initial.height < 0) {
    m.warnings.push_back(spec.initial.path + "/height = " + FormatValue(*spec.initial.height) + " " + len +
                         ": the lowest " + (spec.initial.height_of.empty() ? "spring tip" : "point") +
                         " starts " + FormatValue(-*spec.initial.height) + " " + len +
                         " inside the ground and is pushed out from the first step");
  }
}

std::vector<std::string> CrushBeyondLength(const Model& m,
                                           const std::vector<std::pair<std::string, double>>& metrics) {
  std::map<std::string, double> crush;
  for (const auto& [name, v] : metrics) crush.emplace(name, v);
  std::vector<std::string> out;
  for (int s = 0; s < m.nspring; ++s) {
    const auto it = crush.find("springs/" + PathName(m.spring_id[s]) + "/max_crush");
    if (it == crush.end() || !(it->second > m.spring_length[s])) continue;
    out.push_back("spring \"" + m.spring_id[s] + "\" crushed " + FormatValue(it->second) + " " + m.units.length +
                  ", more than its length " + FormatValue(m.spring_length[s]) + " " + m.units.length +
                  ": its attachment went through the ground plane");
  }
  return out;
}

}  // namespace openkrash
