#include "engine/StopSignal.h"

#include <signal.h>

namespace dysmal {

namespace {
volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_stop_signal(int sig) {
  g_stop = sig;
  // The next one of this signal takes the default action: a run stuck in a long step can still
  // be ended.
  std::signal(sig, SIG_DFL);
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // interrupted writes resume instead of failing with EINTR
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

const volatile std::sig_atomic_t* stop_flag() {
  return &g_stop;
}

void reset_stop_flag() {
  g_stop = 0;
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    default:
      return "a signal";
  }
}

}  // namespace dysmal
