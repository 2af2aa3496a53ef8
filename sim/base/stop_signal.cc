#include "sim/base/stop_signal.h"

#include <csignal>

namespace saa::sim {
namespace {

volatile std::sig_atomic_t g_stop = 0;

void OnStop(int sig) { g_stop = sig; }

}  // namespace

void CatchStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = OnStop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

int StopSignal() { return g_stop; }

}  // namespace saa::sim
