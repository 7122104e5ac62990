// `openkrash run` and `openkrash check`.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "engine/compile_warnings.h"
#include "engine/diagnostics.h"
#include "engine/energy.h"
#include "engine/simulation.h"
#include "scheduler/commands.h"
#include "scheduler/model_loader.h"
#include "scheduler/resource_guard.h"
#include "scheduler/run_writer.h"
#include "scheduler/stop_signals.h"

namespace openkrash {
namespace {

void PrintWarnings(const Model& m) {
  for (const std::string& w : m.warnings) std::cerr << m.source_file << ": warning: " << w << "\n";
}

}  // namespace

int CommandCheck(const CheckArgs& a) {
  const Model m = LoadModelFile(a.model);
  double mt = 0;
  Vec3 cg = Vec3::Zero();
  for (int i = 0; i < m.nmass; ++i) {
    mt += m.mass_m[i];
    cg += m.mass_m[i] * m.init_p[i];
  }
  cg /= mt;
  std::printf("model      %s (%s)\n", m.name.c_str(), a.model.c_str());
  std::printf("units      %s, gravity %g %s/s^2\n", m.units.name.c_str(), m.gravity, m.units.length.c_str());
  std::printf("masses     %d   nodes %d   beams %d   springs %d\n", m.nmass, m.nnode, m.nbeam, m.nspring);
  std::printf("total mass %.6g %s, weight %.6g %s\n", mt, m.units.mass.c_str(), mt * m.units.g0,
              m.units.force.c_str());
  std::printf("c.g.       [%.6g, %.6g, %.6g] %s (at t = 0)\n", cg.x(), cg.y(), cg.z(), m.units.length.c_str());
  std::printf("run        t_end %g s, dt %g s, output every %d steps, integrator %s\n", m.t_end, m.dt,
              m.output_every, m.integrator == Integrator::kKrash ? "krash" : "verlet");
  std::printf("stable dt  %.4g s (omega_max %.4g rad/s, stiffest: %s)\n", m.dt_stable, m.omega_max,
              m.stiffest.c_str());
  for (const std::string& w : m.warnings) std::printf("warning    %s\n", w.c_str());
  return 0;
}

namespace {

// Forwards to the run writer, but an interrupted run commits nothing: the
// writer's destructor then removes its temporary (docs/command-line.md, "Exit status").
class CommitUnlessInterrupted : public OutputSink {
 public:
  explicit CommitUnlessInterrupted(H5RunWriter* inner) : inner_(inner) {}
  void Begin(const Model& m, const std::vector<ChannelInfo>& channels) override { inner_->Begin(m, channels); }
  void Write(const double* row) override { inner_->Write(row); }
  bool wants_rows() const override { return inner_->wants_rows(); }
  void WriteArray(const ChannelInfo& channel, const std::vector<double>& data) override {
    inner_->WriteArray(channel, data);
  }
  void End(const Model& m, const RunSummary& s) override {
    if (s.status != RunStatus::kInterrupted) inner_->End(m, s);
  }

 private:
  H5RunWriter* inner_;
};

// The output file must be a new name in an existing directory, and never the
// model it is computed from.
void CheckOutputPath(const std::string& model, const std::string& output) {
  namespace fs = std::filesystem;
  Diagnostics d;
  const fs::path out(output);
  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  std::error_code ec;
  if (output.empty()) {
    d.Error("", "-o needs a file name");
  } else if (!fs::is_directory(parent, ec)) {
    d.Error("", "the directory \"" + parent.string() + "\" does not exist (create it first)");
  } else if (fs::is_directory(out, ec)) {
    d.Error("", "is a directory: give a file name, e.g. " + (out / "run.h5").string());
  } else if (fs::exists(out, ec) && fs::equivalent(out, fs::path(model), ec)) {
    d.Error("", "is the model file itself: the run would overwrite its own input; give another -o");
  }
  if (!d.empty()) throw InputError(output, d);
}

}  // namespace

int CommandRun(const RunArgs& a) {
  CheckOutputPath(a.model, a.output);
  StopSignals signals;
  const Model m = LoadModelFile(a.model);
  PrintWarnings(m);
  ResourceLimits limits;
  limits.max_output = ParseSizeOption("--max-output", a.max_output);
  limits.max_memory = ParseSizeOption("--max-memory", a.max_memory);
  const RunEstimate e = EstimateRun(m, /*time_histories=*/true);
  const Budget budget = MeasureBudget(a.output, limits);
  if (!a.quiet) {
    std::fprintf(stderr, "%s: estimate: up to %s to %s (%.0f rows x %d values), up to %s of memory\n",
                 a.model.c_str(), FormatBytes(e.file_bytes).c_str(), a.output.c_str(), e.rows, e.row_width,
                 FormatBytes(e.memory_bytes).c_str());
  }
  CheckBudget(a.model, "the run", e.file_bytes, e.memory_bytes, budget);

  RunWriterOptions opt;
  opt.model_file = a.model;
  opt.float64 = m.output_float64;
  if (!m.output_compression.empty()) ParseCodec(m.output_compression.c_str(), &opt.codec);
  H5RunWriter writer(a.output, opt);
  CommitUnlessInterrupted sink(&writer);
  const RunSummary s = RunSimulation(m, &sink, StopSignals::flag());
  if (s.status == RunStatus::kInterrupted) {
    std::fprintf(stderr, "%s: interrupted at t = %.6g s: nothing written to %s\n", a.model.c_str(), s.t_reached,
                 a.output.c_str());
    return kExitInterrupted;
  }
  std::printf("%s: %s at t = %.6g s after %lld steps -> %s\n", a.model.c_str(), StatusName(s.status),
              s.t_reached, static_cast<long long>(s.steps), a.output.c_str());
  if (!s.message.empty()) std::fprintf(stderr, "%s: %s\n", a.model.c_str(), s.message.c_str());
  for (const std::string& w : CrushBeyondLength(m, s.FlatMetrics()))
    std::fprintf(stderr, "%s: warning: %s\n", a.model.c_str(), w.c_str());
  if (!a.quiet) {
    // Every metric by its one name (engine/metrics.h), as query and criteria spell it.
    const auto metrics = s.FlatMetrics();
    const auto units = s.FlatUnits();
    for (size_t k = 0; k < metrics.size(); ++k)
      std::printf("  %-44s %14.6g %s\n", metrics[k].first.c_str(), metrics[k].second, units[k].second.c_str());
  }
  return s.status == RunStatus::kDiverged ? kExitDiverged : 0;
}

}  // namespace openkrash
