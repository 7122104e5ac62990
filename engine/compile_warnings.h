#pragma once
// Warnings about a model that compiles but is probably not what its author
// meant: the run goes ahead, and `openkrash check`, `run` and `sweep` print
// them (Model::warnings).
//
//   initial.height < 0   the lowest spring tip (or the named mass) starts
//                        inside the ground: the springs push from the first
//                        step, as if the model had been dropped from below
//                        the surface.
//
// A crush beyond a spring's length is a warning of the run, not of the
// model (CrushBeyondLength): a curve may well go on past the length (a
// force-crush law of a collapsing compartment, docs/models/widebody-
// section.md), but a run that gets there has carried the attachment point
// through the ground plane.
#include <string>
#include <utility>
#include <vector>

#include "engine/model.h"
#include "engine/spec.h"

namespace openkrash {

// Appends the warnings above to model->warnings (after Compile).
void AddInputWarnings(const ModelSpec& spec, Model* model);

// After a run: one line per spring whose largest crush (the summary's
// springs/<id>/max_crush, in `metrics`) passed its free length.
std::vector<std::string> CrushBeyondLength(const Model& model,
                                           const std::vector<std::pair<std::string, double>>& metrics);

}  // namespace openkrash
