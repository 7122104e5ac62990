#pragma once
// One MPI rank's cases (docs/cluster.md): a CasePool of `jobs` TBB threads
// fed by the rank's message loop, which never runs a case itself (it
// answers messages meanwhile; CasePoolOptions::caller_joins = false). Each
// case runs through the pool as in one process (RunCase, the result writer,
// reading back finished cases), so its file is the same bytes whichever
// rank runs it. Results are queued for the loop to collect with TakeDone;
// WaitForDone sleeps until one comes or a timeout passes, so an idle loop
// costs no CPU. No MPI here.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <unordered_set>
#include <utility>
#include <vector>

#include <tbb/global_control.h>

#include "scheduler/case_pool.h"
#include "scheduler/sweep_runner.h"

namespace openkrash {

class RankPool {
 public:
  // `plan`, `stop` and `rerun` must outlive the pool. jobs <= 0: the cores
  // this process may use (its MPI binding or Slurm allocation).
  RankPool(const SweepPlan& plan, const std::string& dir, int jobs, const std::atomic<bool>* stop,
           const std::unordered_set<std::string>* rerun);
  ~RankPool();

  int jobs() const { return jobs_; }
  // Cases the rank holds at once: one per thread, plus a few queued so that
  // a thread never waits for the round trip to rank 0.
  size_t capacity() const { return static_cast<size_t>(jobs_) + Prefetch(jobs_); }
  static size_t Prefetch(int jobs) { return static_cast<size_t>(std::max(1, jobs / 4)); }
  // Submitted and not yet collected by TakeDone.
  size_t holding() const;

  void Run(uint64_t ticket, const CaseParams& params);
  std::vector<std::pair<uint64_t, CaseResult>> TakeDone();
  // Returns when a result is waiting or after `timeout`.
  void WaitForDone(std::chrono::microseconds timeout);
  // Waits for every case and every file commit (the pool's Wait).
  void Finish();
  std::vector<ResultWriter::Failure> WriterFailures();
  double writer_seconds();

 private:
  int jobs_;
  // TBB's default limit is one worker per core minus the calling thread;
  // this rank's calling thread takes no case, so allow `jobs` workers.
  tbb::global_control workers_;
  std::unique_ptr<CasePool> pool_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::vector<std::pair<uint64_t, CaseResult>> done_;
  size_t holding_ = 0;
};

}  // namespace openkrash
