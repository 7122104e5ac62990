#include "scheduler/rank_pool.h"

namespace openkrash {

RankPool::RankPool(const SweepPlan& plan, const std::string& dir, int jobs, const std::atomic<bool>* stop,
                   const std::unordered_set<std::string>* rerun)
    : jobs_(ResolveJobs(jobs)),
      workers_(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(jobs_) + 1),
      pool_(std::make_unique<CasePool>(
          plan, dir, jobs_, stop, CaseCallback{},
          CasePoolOptions{.remember_results = false, .rerun = rerun, .caller_joins = false})) {}

RankPool::~RankPool() {
  pool_.reset();  // waits for the running cases
}

size_t RankPool::holding() const {
  std::lock_guard<std::mutex> lock(mu_);
  return holding_;
}

void RankPool::Run(uint64_t ticket, const CaseParams& params) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++holding_;
  }
  pool_->Submit(params, [this, ticket](const CaseResult& r) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      done_.emplace_back(ticket, r);
    }
    cv_.notify_one();
  });
}

std::vector<std::pair<uint64_t, CaseResult>> RankPool::TakeDone() {
  std::vector<std::pair<uint64_t, CaseResult>> out;
  std::lock_guard<std::mutex> lock(mu_);
  out.swap(done_);
  holding_ -= out.size();
  return out;
}

void RankPool::WaitForDone(std::chrono::microseconds timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait_for(lock, timeout, [&] { return !done_.empty(); });
}

void RankPool::Finish() { pool_->Wait(); }

std::vector<ResultWriter::Failure> RankPool::WriterFailures() { return pool_->writer().Failures(); }

double RankPool::writer_seconds() { return pool_->writer().busy_seconds(); }

}  // namespace openkrash
