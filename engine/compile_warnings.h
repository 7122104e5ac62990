#pragma once
// Warnings about a model that compiles but is probably not what its author
// meant: the run goes ahead, and `openkrash check`, `run` and `sweep` print
// them (Model::warnings).
//
//   initial.height < 0   the lowest spring tip (or the named mass) starts
//                        inside the ground: the springs push from the first
//                        step, as if the model had been dropped from below
//                        the surface.
//   crush > length       a spring's crush curve goes on beyond the spring's
//                        free length: crushing that far would carry the
//                        attachment point through the ground, so the end of
//                        the curve is not a physical state.
#include "engine/model.h"
#include "engine/spec.h"

namespace openkrash {

// Appends the warnings above to model->warnings (after Compile).
void AddInputWarnings(const ModelSpec& spec, Model* model);

}  // namespace openkrash
