#include "scheduler/stop_signals.h"

#include <csignal>

namespace openkrash {
namespace {

std::atomic<bool> g_stop{false};
struct sigaction g_old_int, g_old_term;

extern "C" void OnStopSignal(int) { g_stop.store(true); }

}  // namespace

StopSignals::StopSignals() {
  g_stop.store(false);
  struct sigaction sa = {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // the second signal takes the default action
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

const std::atomic<bool>* StopSignals::flag() { return &g_stop; }
bool StopSignals::StopRequested() { return g_stop.load(); }

}  // namespace openkrash
