#pragma once
// The sweep service's data directory (docs/service.md "Persistence"). The
// queue is the directory: everything the service knows about a sweep is on
// disk, written atomically, so a server killed at any moment (kill -9
// included) starts again where it was.
//
//   DIR/.serve.lock             flock(2) held by the one server of DIR
//   DIR/models/NAME.json        models a sweep may name instead of inlining one
//   DIR/staging/                submissions being written; cleared at start
//   DIR/sweeps/<id>/            one accepted sweep, appearing by one rename:
//       request.json            the document as posted (bytes)
//       sweep.json              the sweep file run (model -> "model.json")
//       model.json              the model (inline object, or a copy of NAME)
//       state.json              queue state (SweepState), atomically replaced
//       results/                the sweep result directory of RunSweep
//                               (manifest.json, cases/, results.h5)
//
// Ids are "s" + six digits, given in order of acceptance; the queue runs
// sweeps in that order. Every path the service opens is built from a
// validated id or name and checked to resolve (symlinks followed) inside
// DIR: a symlink that leads out of DIR is treated as absent.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace openkrash::service {

// Queue states of a sweep. "finished" means every case is recorded (some may
// have failed: SweepState::failed counts them); "failed" means the sweep
// itself could not run (SweepState::message says why).
inline constexpr const char* kQueued = "queued";
inline constexpr const char* kRunning = "running";
inline constexpr const char* kFinished = "finished";
inline constexpr const char* kFailed = "failed";
inline constexpr const char* kCancelled = "cancelled";
bool IsTerminal(const std::string& status);

struct SweepState {
  std::string id;
  uint64_t seq = 0;
  std::string status = kQueued;
  std::string name;           // the sweep document's "name", if any
  std::string model;          // "inline" or the DIR/models name
  std::string submitted, started, ended;  // ISO 8601 UTC, "" if not yet
  std::string message;        // why it failed / was cancelled
  uint64_t total = 0;         // cases; for a bisection search an upper bound
  bool total_is_bound = false;
  uint64_t done = 0, failed = 0;  // as of the last write (live values: queue.h)
  double seconds = 0;         // wall time of the last run

  nlohmann::json ToJson() const;
  // Throws std::runtime_error on a malformed document.
  static SweepState FromJson(const nlohmann::json& doc);
};

bool IsValidSweepId(const std::string& id);    // s000001
bool IsValidCaseId(const std::string& id);     // [A-Za-z0-9._+-]{1,128}, no leading '.'
bool IsValidModelName(const std::string& name);  // [A-Za-z0-9][A-Za-z0-9_.-]*, no "..", <= 128

// "2026-12-17T18:30:01Z".
std::string NowUtc();

class SweepStore {
 public:
  // Creates DIR and its sub-directories if needed; clears DIR/staging.
  explicit SweepStore(const std::string& dir);

  const std::string& root() const { return root_; }  // canonical DIR
  std::string SweepDir(const std::string& id) const;
  std::string SweepFile(const std::string& id) const;    // .../sweep.json
  std::string ResultsDir(const std::string& id) const;   // .../results
  std::string StagingDir() const;
  std::string ModelsDir() const;

  // True when `path` resolves (symlinks followed, the path must exist)
  // to DIR or somewhere below it.
  bool Inside(const std::string& path) const;

  // Every sweep on disk with a readable state, in id order. Directories
  // that are symlinks, have a bad name or an unreadable state are skipped
  // (and logged).
  std::vector<SweepState> LoadAll() const;
  // Atomically replaces DIR/sweeps/<id>/state.json.
  void WriteState(const SweepState& state) const;

  // The next id (one more than the largest ever given, on disk or in this
  // process). Thread-safe only under the caller's lock.
  std::string NextId();

  // Moves a fully written staging directory to DIR/sweeps/<id> (one rename,
  // then the parent is fsynced). Throws on failure.
  void Accept(const std::string& staging, const std::string& id) const;

  // The model file DIR/models/<name> (".json" appended when missing), or
  // nullopt if the name is invalid, absent or resolves outside DIR.
  std::optional<std::string> ModelPath(const std::string& name) const;
  std::vector<std::string> ListModels() const;

 private:
  std::string root_;
  uint64_t next_seq_ = 1;
};

// Holds flock(LOCK_EX | LOCK_NB) on DIR/.serve.lock for its lifetime.
// Throws std::runtime_error naming the holder's pid when another server has it.
class ServeLock {
 public:
  explicit ServeLock(const std::string& dir);
  ~ServeLock();
  ServeLock(const ServeLock&) = delete;
  ServeLock& operator=(const ServeLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace openkrash::service
