#include "scheduler/run_writer.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "openkrash/version.h"
#include "scheduler/atomic_file.h"
#include "scheduler/h5file.h"

namespace openkrash {

std::string SummaryAttributeName(const std::string& metric) {
  std::string s = metric;
  for (char& c : s)
    if (c == '/') c = '.';
  return s;
}

struct H5RunWriter::Impl {
  std::string path;
  RunWriterOptions options;
  std::unique_ptr<h5::AtomicOutput> out;
  h5::File file;
  std::vector<h5::AppendableDataset> datasets;  // streamed series
  std::vector<ChannelInfo> channels;
  // Series of an in-memory file are kept here, whole rows as Write() gets
  // them, and become datasets in End(): no HDF5 call during the run, and
  // every chunk is compressed before End() takes HDF5's lock, which it then
  // holds once per case for the metadata only.
  bool buffered = false;
  size_t row_width = 0;
  size_t nrows = 0;
  std::vector<double> rows;
  bool committed = false;
};

H5RunWriter::H5RunWriter(std::string path, RunWriterOptions options) : impl_(new Impl) {
  impl_->path = std::move(path);
  impl_->options = std::move(options);
}

H5RunWriter::~H5RunWriter() = default;

bool H5RunWriter::committed() const { return impl_->committed; }

void H5RunWriter::Begin(const Model& model, const std::vector<ChannelInfo>& channels) {
  Impl& I = *impl_;
  I.out = std::make_unique<h5::AtomicOutput>(I.path);
  I.channels = channels;
  // Rows the run will write (t = 0 plus every output step).
  const int64_t nsteps = std::max<int64_t>(1, std::llround(model.t_end / model.dt));
  const size_t expected_rows = static_cast<size_t>(nsteps / model.output_every + 2);
  // The file is built in memory (all HDF5 work without system calls under
  // its lock) and written out in one piece by End(); very long runs stream
  // to the temporary instead. Series deflate to about 70 %; post-run
  // arrays (filtered copies) add a part again.
  // Creating the file, its datasets and attributes is one run of HDF5 calls.
  h5::Batch batch;
  double series_bytes = 0;
  if (I.options.time_histories)
    for (const ChannelInfo& c : channels) series_bytes += 8.0 * c.width * expected_rows;
  if (series_bytes <= I.options.in_memory_max_bytes) {
    const double hint = 0.8 * series_bytes + model.source_text.size() + (256 << 10);
    I.file = h5::File::CreateInMemory(I.out->temp_path(), static_cast<size_t>(hint));
  } else {
    I.file = h5::File::Create(I.out->temp_path());
  }
  I.buffered = I.options.time_histories && I.file.in_memory();
  if (I.buffered) {
    I.row_width = 0;
    for (const ChannelInfo& c : channels)
      I.row_width = std::max<size_t>(I.row_width, c.offset + c.width);
    I.rows.reserve(I.row_width * expected_rows);
  } else if (I.options.time_histories) {
    I.datasets.reserve(channels.size());
    for (const ChannelInfo& c : channels)
      I.datasets.push_back(I.file.CreateAppendable("/" + c.path, c.width, c.units, c.description,
                                                   expected_rows));
  }
  h5::File& f = I.file;
  f.SetAttr("/", "schema", "openkrash.run/1");
  f.SetAttr("/", "program", std::string("openkrash ") + kVersion);
  f.SetAttr("/", "model_name", model.name);
  f.SetAttr("/", "model_file", I.options.model_file);
  f.SetAttr("/", "units", model.units.name);
  f.SetAttr("/", "integrator", model.integrator == Integrator::kKrash ? "krash" : "verlet");
  f.SetAttr("/", "dt", model.dt);
  f.SetAttr("/", "output_dt", model.dt * model.output_every);
  f.SetAttr("/", "frame", "ground axes x forward, y right, z down; ground surface z = 0");
  if (!I.options.case_id.empty()) f.SetAttr("/", "case_id", I.options.case_id);
  if (!I.options.parameters_json.empty()) f.SetAttr("/", "parameters", I.options.parameters_json);
  f.WriteString("/provenance/model_json", model.source_text, "the model file as read");
  if (!model.warnings.empty()) f.SetAttr("/provenance", "warnings", model.warnings);
}

void H5RunWriter::Write(const double* row) {
  Impl& I = *impl_;
  if (!I.options.time_histories) return;
  if (I.buffered) {
    I.rows.insert(I.rows.end(), row, row + I.row_width);
    ++I.nrows;
    return;
  }
  for (size_t k = 0; k < I.datasets.size(); ++k) I.datasets[k].Append(row + I.channels[k].offset, 1);
}

void H5RunWriter::WriteArray(const std::string& path, const std::vector<double>& data, int width,
                             const std::string& units, const std::string& description) {
  Impl& I = *impl_;
  if (!I.options.time_histories || width < 1) return;
  const hsize_t w = static_cast<hsize_t>(width);
  I.file.WriteArray("/" + path, data.data(), {data.size() / w, w}, units, description);
}

void H5RunWriter::End(const Model& model, const RunSummary& s) {
  Impl& I = *impl_;
  h5::File& f = I.file;
  // Compress every series (or, streamed, its last chunk) first; the HDF5
  // calls that follow, down to the close, then run as one batch.
  std::vector<h5::FilteredArray> series;
  if (I.buffered && I.nrows > 0) {
    series.reserve(I.channels.size());
    std::vector<double> column;
    for (const ChannelInfo& c : I.channels) {
      column.resize(I.nrows * c.width);
      for (size_t r = 0; r < I.nrows; ++r)
        std::copy_n(I.rows.data() + r * I.row_width + c.offset, c.width,
                    column.data() + r * c.width);
      series.push_back(h5::FilterArray(
          column.data(), c.width == 1 ? std::vector<hsize_t>{I.nrows}
                                      : std::vector<hsize_t>{I.nrows, hsize_t(c.width)}));
    }
    I.rows = std::vector<double>();
  }
  for (auto& d : I.datasets) d.Filter();
  std::optional<h5::Batch> batch(std::in_place);
  if (I.buffered) {
    for (size_t k = 0; k < I.channels.size(); ++k) {
      const ChannelInfo& c = I.channels[k];
      if (k < series.size()) {
        f.WriteFiltered("/" + c.path, series[k], c.units, c.description);
        series[k] = h5::FilteredArray();  // now in the image
      } else  // no rows: the empty series, as streamed
        f.CreateAppendable("/" + c.path, c.width, c.units, c.description).Close();
    }
  }
  for (auto& d : I.datasets) d.Close();
  f.RequireGroup("/summary");
  f.SetAttr("/summary", "status", StatusName(s.status));
  f.SetAttr("/summary", "message", s.message);
  nlohmann::json units = nlohmann::json::object();
  for (size_t k = 0; k < s.metrics.size(); ++k) {
    const std::string name = SummaryAttributeName(s.metrics[k].first);
    f.SetAttr("/summary", name, s.metrics[k].second);
    if (k < s.units.size()) units[name] = s.units[k].second;
  }
  f.SetAttr("/summary", "units", units.dump());
  f.SetAttr("/", "status", StatusName(s.status));
  for (const auto& a : s.number_attrs)
    if (f.Exists(a.path)) f.SetAttr(a.path, a.name, a.value);
  for (const auto& a : s.text_attrs)
    if (f.Exists(a.path)) f.SetAttr(a.path, a.name, a.value);
  (void)model;
  if (f.in_memory()) {
    const h5::FileImage image = f.CloseToImage();
    batch.reset();
    I.out->CommitBytes(image.data(), image.size());
  } else {
    f.Close();
    batch.reset();
    I.out->Commit();
  }
  I.committed = true;
}

}  // namespace openkrash
