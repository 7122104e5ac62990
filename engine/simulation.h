#pragma once
// The run driver: a Simulation owns one State and Workspace for a shared
// const Model and advances it step by step; RunSimulation drives it to
// t_end, hands samples to an OutputSink and returns the summary.
//
// Numerical failure is a status, not an exception and never NaN in the
// output: every step checks that the state is finite, every output step
// checks the energy balance. E_TOT may not grow by more than
// divergence_factor (default 3) times the largest energy put into the
// structure so far (initial KE + SE, gravity's work, external work): a
// stable integration only loses energy (krash) or oscillates about its
// shadow energy (verlet: by 1/(1 - (ωΔt/2)²), 2.8× at ω·Δt = 1.6), while
// an unstable one grows geometrically and crosses any such bound in a few
// steps. On failure the run stops with the time, the mass and the likely
// cause, and the output holds what was computed.
#include <array>
#include <atomic>
#include <string>
#include <utility>
#include <vector>

#include "engine/channels.h"
#include "engine/energy.h"
#include "engine/filter.h"
#include "engine/injury.h"
#include "engine/model.h"
#include "engine/state.h"

namespace openkrash {

struct RunSummary {
  RunStatus status = RunStatus::kRunning;
  std::string message;  // one line; empty when finished normally
  double t_reached = 0;
  int64_t steps = 0;
  // Run metrics (metrics.h RunMetricTable order): "floor_g_max", ...
  struct RunMetric {
    std::string name;
    double value;
    std::string units, description;
  };
  std::vector<RunMetric> metrics;
  // Entity metrics (EntityMetricTable order): one value per entity.
  struct EntityMetric {
    Entity entity;
    std::string name, units, description;
    std::vector<double> values;
    bool nan_if_absent = false;  // NaN marks entities without a value
  };
  std::vector<EntityMetric> entity_metrics;
  struct EntityText {
    Entity entity;
    std::string name, description;
    std::vector<std::string> values;
  };
  std::vector<EntityText> entity_texts;
  // Each entity's name in metric names (PathName of its id), per kind.
  std::array<std::vector<std::string>, kEntityKinds> names;

  // A run metric ("floor_g_max", "cg/peak_accel_g") or an entity metric
  // ("masses/floor_C/peak_accel_g"); `fallback` when there is none.
  double Metric(const std::string& name, double fallback = 0) const;
  // Every number by its one name (metrics.h): run metrics, then each entity
  // metric entity by entity.
  std::vector<std::pair<std::string, double>> FlatMetrics() const;
  // The units of FlatMetrics(), in the same order.
  std::vector<std::pair<std::string, std::string>> FlatUnits() const;
};

const char* StatusName(RunStatus s);

class OutputSink;

// Running results gathered every integration step (peaks, filters,
// occupant measures, c.g. motion) and at output steps (volumes); read by the
// channels and the summary (monitors.cc has the design note). Update() runs
// inside Step() and never allocates; everything is sized by Init().
class Monitors {
 public:
  void Init(const Model& model, const State& state);
  // Every integration step (inside Simulation::Step).
  void Update(const Model& model, const State& state, const Workspace& ws);
  // At output steps: occupiable volumes and penetrations (the convex-hull
  // kind allocates, so this is outside Step()).
  void UpdateOutput(const Model& model, const State& state);
  // The integration step of each row handed to the sink, to sample the
  // post-run (CFC-filtered) histories at the same instants.
  void NoteOutputRow(int64_t step);
  // End of run: CFC filters, HIC, SI, Brinkley, head strike; then the
  // summary from the metric tables (metrics.h).
  void Finish(const Model& model, const State& state, RunSummary* summary);
  // The values of a post-run channel (ChannelDef::sample == nullptr) at
  // the output rows, row by row (rows x count x width); false when it has
  // none for this run (e.g. the CFC filter could not be applied).
  bool PostRunChannel(const Model& model, const ChannelInfo& channel, std::vector<double>* data) const;

  // --- per mass (nmass) ---
  // Accelerometer reading (specific force, body axes) at the last step, and
  // running peaks of its magnitude in g with time.
  std::vector<Vec3> accel_B;
  std::vector<double> peak_accel_g, peak_accel_t;
  std::vector<double> peak_accel2;  // the same peak, squared, model units
  // Online first-order lag filter of the reading (3 per mass, one tau), its
  // value and the peak of its magnitude. The filters' states are arrays per
  // axis over the masses (lag_y output, lag_x previous input), stepped
  // four masses at a time with the gains of `lag` (LagFilter::Step's
  // arithmetic exactly).
  LagFilter lag{0.0};
  std::array<std::vector<double>, 3> lag_y, lag_x;
  std::vector<Vec3> accel_lag_B;
  std::vector<double> peak_lag_g, peak_lag_t;
  std::vector<double> peak_lag2;

  // --- full-rate accelerometer histories for the CFC filter ---
  // Slots for the recorded masses (floor, seat, occupant masses):
  // hist[(slot * 3 + axis) * hist_cap + k], k = integration step. Memory:
  // 3 doubles x recorded masses x (t_end/dt + 1) steps.
  std::vector<int> record_mass, mass_record;
  int64_t hist_cap = 0, hist_n = 0;
  std::vector<double> hist;  // raw readings until Finish, CFC-filtered after
  bool cfc_applied = false;
  std::string cfc_note;      // why the CFC filter was not applied
  std::vector<double> peak_cfc_g, peak_cfc_t;  // per slot
  std::vector<int64_t> output_steps;

  // --- occupants (noccupant) ---
  std::vector<ResponseOscillator> dri_osc;
  std::vector<double> dri_a0;       // spine-axis reading at t = 0, g
  std::vector<double> dri;          // DRI at the last step
  std::vector<double> dri_max, dri_t, dri_min, dri_tmin;
  std::vector<HicResult> hic15, hic36, head_hic15, head_hic36;
  std::vector<double> si, head_si, head_peak_g;
  std::vector<BrinkleyResult> brinkley[3];  // risk low, medium, high
  std::vector<bool> head_ok;

  // --- occupiable volumes (nvolume) and watched points ---
  std::vector<double> volume0, volume, volume_min, volume_min_t;
  std::vector<double> penetration, penetration_max, penetration_t;  // per watch point
  std::vector<Vec3> volume_pts;  // scratch corner positions
  std::vector<ConvexHull> hull;  // per volume (hull kind only)

  // --- c.g. motion of the non-fixed masses ---
  double cg_mass = 0;
  Vec3 cg_a = Vec3::Zero();
  Vec3 cg_force = Vec3::Zero();  // resultant external force: sum m (a - g)
  // Position and velocity of the c.g. now (output rows and the summary
  // read them; the per-step peak needs only the acceleration).
  void CgMotion(const Model& model, const State& state, Vec3* p, Vec3* v) const;
  double cg_peak_g = 0, cg_peak_t = 0;  // |cg_force| / (M g)

  // --- peaks of beams and springs ---
  std::vector<double> peak_spring_force;

  double energy_initial_ke = 0;
  EnergyTotals energy0;
  // The energy at the last output step (CheckEnergy), which the energy
  // channels and the summary read: computed once per output step.
  EnergyTotals energy_last;
  int64_t energy_last_step = 0;
  double energy_in_max = 0;
  double drift_max = 0;  // largest |E_TOT - E_TOT(0)|

 private:
  void UpdateCg(const Model& model, const State& state);
  bool finished_ = false;
};

class OutputSink {
 public:
  virtual ~OutputSink() = default;
  // False: the sink keeps no time histories, so RunSimulation samples no
  // rows (Begin and End are still called).
  virtual bool wants_rows() const { return true; }
  virtual void Begin(const Model& model, const std::vector<ChannelInfo>& channels) = 0;
  // One row per output step: ChannelRowWidth(channels) values.
  virtual void Write(const double* row) = 0;
  // A post-run channel (the CFC-filtered readings), known only after the
  // run: rows x channel.count x channel.width values, row by row. Called
  // between the last Write() and End(). Default: dropped.
  virtual void WriteArray(const ChannelInfo& channel, const std::vector<double>& data) {
    (void)channel, (void)data;
  }
  // A saved state (restart.h) at time t, integration step `step`, handed
  // over right after that step's row. Default: dropped.
  virtual void SaveState(double t, int64_t step, const std::vector<double>& state) {
    (void)t, (void)step, (void)state;
  }
  virtual void End(const Model& model, const RunSummary& summary) = 0;
};

class Simulation {
 public:
  explicit Simulation(const Model& model);
  // One integration step. Returns false (and sets status) on divergence.
  // `output`: the step's per-beam outputs (Workspace::beam_g_total,
  // beam_length) will be read; RunSimulation passes false between output
  // steps, which saves writing them.
  bool Step(bool output = true);
  // Energy-balance check (call at output steps); computes the energy of the
  // state once (Monitors::energy_last).
  bool CheckEnergy();
  // Output-step monitors (volumes, penetrations); call at output steps.
  void SampleOutput() { mon_.UpdateOutput(model_, state_); }
  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  State& mutable_state() { return state_; }
  const Workspace& workspace() const { return ws_; }
  Workspace& mutable_workspace() { return ws_; }
  const Monitors& monitors() const { return mon_; }
  Monitors& mutable_monitors() { return mon_; }
  const std::string& failure() const { return failure_; }

 private:
  void Fail(const std::string& what);
  const Model& model_;
  State state_;
  Workspace ws_;
  Monitors mon_;
  std::string failure_;
};

// Initial state and workspace for a model (sized once).
State MakeInitialState(const Model& model);
Workspace MakeWorkspace(const Model& model);

// What RunSimulation does beyond running the model from t = 0.
struct RunOptions {
  // Save the full state (restart.h) at the output step nearest each of
  // these times (s), handing it to the sink (OutputSink::SaveState).
  std::vector<double> save_times;
  // Continue from this saved state instead of starting at t = 0; the rows
  // written start at its time. RestoreRunState's std::invalid_argument
  // propagates when it is not a state of this model.
  const std::vector<double>* restart = nullptr;
};

// The integration steps RunSimulation saves at for `times` (sorted, unique).
std::vector<int64_t> SaveSteps(const Model& model, const std::vector<double>& times);

// Runs to t_end (or until `cancel` becomes true). `sink` may be null.
RunSummary RunSimulation(const Model& model, OutputSink* sink,
                         const std::atomic<bool>* cancel = nullptr,
                         const RunOptions& options = RunOptions());

}  // namespace openkrash
