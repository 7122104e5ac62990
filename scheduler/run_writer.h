#pragma once
// The HDF5 writer of one run (SPEC §5): an OutputSink that turns every
// engine channel into a chunked, compressed dataset under its path, with
// units and description attributes, and writes /summary and provenance at
// the end. The file is built in memory (h5::File::CreateInMemory: HDF5's
// global lock is then never held across a system call): Write() only keeps
// the rows, and End() compresses every series (outside HDF5's lock), makes
// the datasets in one batch of HDF5 calls, and writes the file under a
// temporary name, fsyncs and renames it into place (atomic_file.h), so a
// reader never sees half a file. Runs too long to hold in memory stream
// their series to the temporary instead, one chunk at a time. A diverged
// run still commits, with status "diverged".
#include <memory>
#include <string>
#include <vector>

#include "engine/simulation.h"

namespace openkrash {

struct RunWriterOptions {
  std::string model_file;  // provenance
  std::string case_id;     // sweep case id, "" for a single run
  std::string parameters_json;  // sweep case parameters, "" for a single run
  bool time_histories = true;   // false: /summary and provenance only
  // Series larger than this (uncompressed bytes) stream to the temporary
  // file instead of being built in memory: an in-memory case peaks at about
  // 1.7x its series (the rows, then their compressed chunks and the file
  // image), so 64 MB keeps a 64-thread node under 8 GB; a section-drop case
  // has 5 MB. Both ways give the same datasets.
  double in_memory_max_bytes = 64.0 * (1 << 20);
};

class H5RunWriter : public OutputSink {
 public:
  H5RunWriter(std::string path, RunWriterOptions options);
  ~H5RunWriter() override;
  void Begin(const Model& model, const std::vector<ChannelInfo>& channels) override;
  void Write(const double* row) override;
  // Post-run arrays (CFC-filtered histories, HIC windows): /<path>, dims
  // {rows, width}; skipped when time histories are off.
  void WriteArray(const std::string& path, const std::vector<double>& data, int width,
                  const std::string& units, const std::string& description) override;
  void End(const Model& model, const RunSummary& summary) override;
  // True once End() has renamed the file into place.
  bool committed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes the summary group of a run into an open file (shared with the
// sweep's per-case files).
std::string SummaryAttributeName(const std::string& metric);

}  // namespace openkrash
