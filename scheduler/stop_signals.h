#pragma once
// SIGINT and SIGTERM as a stop request (docs/command-line.md, "Exit status":
// 130): while a
// StopSignals lives, either signal sets StopRequested() instead of killing
// the process, so a run or a sweep stops between steps, commits nothing
// partial and removes its temporaries. A second signal takes the default
// action (the process dies at once, which is also safe: every result is
// committed by an atomic rename).
#include <atomic>

namespace openkrash {

class StopSignals {
 public:
  StopSignals();   // clears the flag, installs the handlers
  ~StopSignals();  // restores the previous handlers
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The flag the handlers set; hand it to RunSimulation / RunSweep.
  static const std::atomic<bool>* flag();
  static bool StopRequested();
};

// Exit status after a stop request.
inline constexpr int kExitInterrupted = 130;

}  // namespace openkrash
