#include "engine/simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <sstream>

#include "engine/beam.h"
#include "engine/fp_env.h"
#include "engine/integrator.h"
#include "engine/restart.h"

namespace openkrash {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

double RunSummary::Metric(const std::string& name, double fallback) const {
  for (const auto& m : metrics)
    if (m.name == name) return m.value;
  // group/<entity name>/metric
  const size_t a = name.find('/'), b = name.rfind('/');
  if (a == std::string::npos || a == b) return fallback;
  const std::string group = name.substr(0, a), entity = name.substr(a + 1, b - a - 1),
                    metric = name.substr(b + 1);
  for (const EntityMetric& em : entity_metrics) {
    if (em.name != metric || group != EntityGroup(em.entity)) continue;
    const std::vector<std::string>& ids = names[static_cast<int>(em.entity)];
    for (size_t i = 0; i < ids.size(); ++i)
      if (ids[i] == entity) return em.values[i];
  }
  return fallback;
}

std::vector<std::pair<std::string, double>> RunSummary::FlatMetrics() const {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& m : metrics) out.emplace_back(m.name, m.value);
  for (const EntityMetric& em : entity_metrics) {
    const std::vector<std::string>& ids = names[static_cast<int>(em.entity)];
    for (size_t i = 0; i < ids.size(); ++i)
      out.emplace_back(std::string(EntityGroup(em.entity)) + "/" + ids[i] + "/" + em.name, em.values[i]);
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> RunSummary::FlatUnits() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& m : metrics) out.emplace_back(m.name, m.units);
  for (const EntityMetric& em : entity_metrics) {
    const std::vector<std::string>& ids = names[static_cast<int>(em.entity)];
    for (size_t i = 0; i < ids.size(); ++i)
      out.emplace_back(std::string(EntityGroup(em.entity)) + "/" + ids[i] + "/" + em.name, em.units);
  }
  return out;
}

const char* StatusName(RunStatus s) {
  switch (s) {
    case RunStatus::kRunning: return "running";
    case RunStatus::kFinished: return "finished";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kInterrupted: return "interrupted";
  }
  return "unknown";
}

State MakeInitialState(const Model& m) {
  State s;
  s.y.Resize(m.nmass);
  s.y_prev.Resize(m.nmass);
  s.f.Resize(m.nmass);
  for (int i = 0; i < m.nmass; ++i) {
    s.y.p_W[i] = m.init_p[i];
    s.y.q_WB[i] = m.init_q[i];
    s.y.v_W[i] = m.init_v[i];
    s.y.w_B[i] = m.init_w_B[i];
  }
  s.y_prev = s.y;
  if (m.init_histories) s.h = *m.init_histories;  // preloaded by the initial balance
  else ResetHistories(m, s.h);
  return s;
}

Workspace MakeWorkspace(const Model& m, const simd::Kernels& kernels) {
  Workspace ws;
  ws.kernels = &kernels;
  ws.y_trial.Resize(m.nmass);
  ws.f_trial.Resize(m.nmass);
  for (int k = 0; k < 9; ++k) ws.R_WB[k].assign(m.nmass, k % 4 == 0 ? 1.0 : 0.0);  // identity
  ws.qdot.assign(m.nmass, Eigen::Vector4d::Zero());
  ws.w_W.assign(m.nmass, Vec3::Zero());
  ws.force_W.assign(m.nmass, Vec3::Zero());
  ws.torque_W.assign(m.nmass, Vec3::Zero());
  ResetHistories(m, ws.h_trial);
  ws.beam_g_total.assign(m.nbeam, BeamVec{});
  ws.beam_length.assign(m.nbeam, 0.0);
  ws.beam_kr.assign(m.nbeam, {1, 1, 1, 1, 1, 1});
  ws.beam_perm_set.assign(m.nbeam, {});
  ws.beam_branch.assign(m.nbeam, {});
  ws.beam_curve_hint.assign(m.nbeam, {});
  return ws;
}

Simulation::Simulation(const Model& model, const simd::Kernels& kernels)
    : model_(model), state_(MakeInitialState(model)), ws_(MakeWorkspace(model, kernels)) {
  const FlushDenormals ftz;  // as every step (fp_env.h)
  InitializeRates(model_, state_, ws_);
  // Peak beam loads count from the first step, as the monitors' peaks do.
  for (LinearBeamBlock& blk : state_.h.linear)
    for (int l = 0; l < 4; ++l) blk.peak_axial[l] = blk.peak_moment2[l] = 0;
  for (BeamState& b : state_.h.beams) b.peak_axial = b.peak_moment2 = 0;
  // The first committed evaluation may carry tiny round-off strain energy;
  // E_TOT(0) includes it, so the balance is measured from here.
  mon_.Init(model_, state_);
}

void Simulation::Fail(const std::string& what) {
  state_.status = RunStatus::kDiverged;
  std::ostringstream o;
  o << "run diverged at t = " << Num(state_.t) << " s: " << what << "; likely cause: ";
  if (model_.dt > model_.dt_stable)
    o << "run.dt = " << Num(model_.dt) << " s is above the stable estimate "
      << Num(model_.dt_stable) << " s set by " << model_.stiffest;
  else
    o << "a stiffening element or a large rotation outran dt = " << Num(model_.dt)
      << " s (stable estimate at t = 0: " << Num(model_.dt_stable) << " s, " << model_.stiffest
      << "); try a smaller dt";
  failure_ = o.str();
}

bool Simulation::Step(bool output) {
  const FlushDenormals ftz;  // subnormal values are zero (fp_env.h)
  ws_.record_beam_outputs = output;
  if (model_.integrator == Integrator::kKrash) StepKrash(model_, state_, ws_);
  else StepVerlet(model_, state_, ws_);

  // Finite-state check: one sum, NaN and Inf propagate into it.
  double sum = 0;
  for (int i = 0; i < model_.nmass; ++i)
    sum += state_.y.p_W[i].sum() + state_.y.v_W[i].sum() + state_.y.w_B[i].sum() +
           state_.f.a_W[i].sum();
  if (!std::isfinite(sum)) {
    for (int i = 0; i < model_.nmass; ++i) {
      if (!state_.y.p_W[i].allFinite() || !state_.y.v_W[i].allFinite() ||
          !state_.y.w_B[i].allFinite() || !state_.f.a_W[i].allFinite()) {
        Fail("the motion of mass \"" + model_.mass_id[i] + "\" became non-finite");
        break;
      }
    }
    return false;
  }
  mon_.Update(model_, state_, ws_);
  return true;
}

bool Simulation::CheckEnergy() {
  const EnergyTotals e = ComputeEnergy(model_, state_);
  mon_.energy_last = e;
  mon_.energy_last_step = state_.step;
  // Energy put in so far: initial KE + SE, gravity's work, external work.
  const double put_in = mon_.energy0.KE + std::abs(mon_.energy0.SE) +
                        std::max(0.0, mon_.energy0.PE - e.PE) + std::abs(e.EW);
  mon_.energy_in_max = std::max(mon_.energy_in_max, put_in);
  const double drift = e.total - mon_.energy0.total;
  mon_.drift_max = std::max(mon_.drift_max, std::abs(drift));
  double mt = 0;
  for (int i = 0; i < model_.nmass; ++i) mt += model_.mass_m[i];
  const double floor = 1e-9 * mt * model_.units.g0;
  if (!std::isfinite(e.total) ||
      drift > model_.divergence_factor * std::max(mon_.energy_in_max, floor)) {
    int worst = 0;
    double worst_ke = -1;
    for (int i = 0; i < model_.nmass; ++i) {
      const double ke = MassKineticEnergy(model_, state_, i);
      if (ke > worst_ke) worst_ke = ke, worst = i;
    }
    Fail("E_TOT grew by " + Num(drift) + " " + model_.units.energy + " (energy put in: " +
         Num(mon_.energy_in_max) + "); the fastest is mass \"" + model_.mass_id[worst] + "\"");
    return false;
  }
  return true;
}

std::vector<int64_t> SaveSteps(const Model& model, const std::vector<double>& times) {
  const int64_t nsteps = std::max<int64_t>(1, std::llround(model.t_end / model.dt));
  const int64_t every = std::max(1, model.output_every);
  std::vector<int64_t> out;
  for (double t : times) {
    // The nearest output step: a multiple of output_every, or the last.
    const int64_t k = std::clamp<int64_t>(std::llround(t / model.dt), 0, nsteps);
    int64_t best = std::min<int64_t>(nsteps, every * std::llround(static_cast<double>(k) / every));
    if (std::llabs(nsteps - k) < std::llabs(best - k)) best = nsteps;
    out.push_back(best);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

RunSummary RunSimulation(const Model& model, OutputSink* sink, const std::atomic<bool>* cancel,
                         const RunOptions& options) {
  Simulation sim(model);
  if (options.restart) RestoreRunState(*options.restart, sim);
  const int64_t k0 = sim.state().step;
  const std::vector<int64_t> save = SaveSteps(model, options.save_times);
  size_t next_save = std::lower_bound(save.begin(), save.end(), k0) - save.begin();
  auto maybe_save = [&](int64_t k) {
    if (!sink || next_save >= save.size() || save[next_save] != k) return;
    sink->SaveState(sim.state().t, k, SaveRunState(sim));
    ++next_save;
  };
  std::vector<ChannelInfo> channels;
  std::vector<double> row;
  SampleScratch scratch;
  const bool rows = sink && sink->wants_rows();
  if (sink) {
    channels = DescribeChannels(model);
    row.assign(ChannelRowWidth(channels), 0.0);
    sink->Begin(model, channels);
  }
  if (rows) {
    SampleChannels(model, sim.state(), sim.workspace(), sim.monitors(), channels, row.data(), &scratch);
    sink->Write(row.data());
    sim.mutable_monitors().NoteOutputRow(k0);
  }
  maybe_save(k0);
  const int64_t nsteps = std::max<int64_t>(1, std::llround(model.t_end / model.dt));
  bool ok = true;
  RunSummary summary;
  for (int64_t k = k0 + 1; k <= nsteps; ++k) {
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      sim.mutable_state().status = RunStatus::kInterrupted;
      summary.message = "interrupted at t = " + Num(sim.state().t) + " s";
      break;
    }
    const bool out_step = (k % model.output_every) == 0 || k == nsteps;
    ok = sim.Step(out_step);
    if (ok && out_step) ok = sim.CheckEnergy();
    if (!ok) break;
    if (out_step) sim.SampleOutput();
    if (rows && out_step) {
      SampleChannels(model, sim.state(), sim.workspace(), sim.monitors(), channels, row.data(), &scratch);
      sink->Write(row.data());
      sim.mutable_monitors().NoteOutputRow(sim.state().step);
    }
    if (out_step) maybe_save(k);
  }
  State& st = sim.mutable_state();
  if (st.status == RunStatus::kRunning) st.status = RunStatus::kFinished;
  // The summary's final energies, unless the last output step computed them.
  if ((st.status == RunStatus::kFinished || st.status == RunStatus::kInterrupted) &&
      sim.monitors().energy_last_step != st.step)
    sim.CheckEnergy();
  summary.status = st.status;
  if (st.status == RunStatus::kDiverged) summary.message = sim.failure();
  summary.t_reached = st.t;
  summary.steps = st.step;
  sim.mutable_monitors().Finish(model, st, &summary);
  if (sink) {
    std::vector<double> data;
    if (rows)
      for (const ChannelInfo& c : channels)
        if (c.post_run() && sim.monitors().PostRunChannel(model, c, &data)) sink->WriteArray(c, data);
    sink->End(model, summary);
  }
  return summary;
}

}  // namespace openkrash
