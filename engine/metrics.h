#pragma once
// Scalar results of a run (the summary), as two tables like the channel
// table (channels.h): run metrics, one number per run ("floor_g_max"), and
// entity metrics, one number per mass, beam, spring, ... ("peak_accel_g" of
// every mass). Monitors::Finish computes what they read; CollectMetrics
// fills a RunSummary from the tables; docs/results-format.md lists them and
// is checked against the tables.
//
// One spelling of each metric everywhere (docs/results-format.md, "Metric
// names"): a run metric by its name ("floor_g_max", "cg/peak_accel_g"); an
// entity metric by group, entity name (PathName of the id) and metric:
// "masses/floor_C/peak_accel_g", "springs/pad/max_crush". Run files store
// run metrics as /summary attributes under that name and entity metrics as
// (n) arrays (/masses/peak_accel_g); summaries, query columns, criteria
// and --where all use the same names.
#include <span>
#include <string>

#include "engine/channels.h"

namespace openkrash {

struct RunSummary;

struct MetricContext {
  const Model& model;
  const State& state;
  const Monitors& mon;
};

struct RunMetricDef {
  const char* name;
  Quantity quantity;
  const char* description;
  double (*get)(const MetricContext& c);
  // nullptr: in every run; else only in runs of models for which it
  // returns true (as ChannelDef::present).
  bool (*present)(const Model& model) = nullptr;
};

// An entity metric: a number per entity, or (text != nullptr) a string.
// NaN means "not defined for this entity" (a beam that did not rupture, a
// mass whose reading is not CFC-filtered); the description says when.
struct EntityMetricDef {
  Entity entity;
  const char* name;
  Quantity quantity;
  const char* description;
  double (*get)(const MetricContext& c, int i);
  std::string (*text)(const MetricContext& c, int i) = nullptr;
  bool nan_if_absent = false;  // NaN is possible (see description)
  // nullptr: for every model that has the entity; else only for models for
  // which it returns true (the strut metrics: models with oleo struts).
  bool (*present)(const Model& model) = nullptr;
};

std::span<const RunMetricDef> RunMetricTable();
std::span<const EntityMetricDef> EntityMetricTable();

// Fills summary->metrics, entity_metrics, entity_texts and the entity names
// from the tables (after Monitors::Finish).
void CollectMetrics(const Model& model, const State& state, const Monitors& mon, RunSummary* summary);

}  // namespace openkrash
