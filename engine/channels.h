#pragma once
// Output channels: what a run records at each output step. The engine
// describes them (path, width, units) and fills one flat row per sample;
// the writer (scheduler/run_writer.h) turns each into an HDF5 dataset. The
// engine knows nothing of files.
#include <string>
#include <vector>

#include "engine/model.h"
#include "engine/state.h"

namespace openkrash {

struct ChannelInfo {
  std::string path;         // e.g. "masses/floor/position"
  int width = 1;            // columns
  std::string units;
  std::string description;
  int offset = 0;           // first column in the flat row
};

class Monitors;  // simulation.h

// An id (any non-empty string, SPEC §1.14) as one name of a result path
// ("masses/<name>/position", metric names): '%' and '/' are percent-encoded
// (%25, %2F) and the names "." and ".." become %2E and %2E%2E, so an id
// never splits into two levels or names the group itself ("fwd/block" is
// masses/fwd%2Fblock, not a group "block" inside mass "fwd"). Other ids,
// the usual case, are their own name.
std::string PathName(const std::string& id);

std::vector<ChannelInfo> DescribeChannels(const Model& model);
int ChannelRowWidth(const std::vector<ChannelInfo>& channels);
void SampleChannels(const Model& model, const State& state, const Workspace& ws,
                    const Monitors& mon, double* row);

}  // namespace openkrash
