#pragma once
// A polite stop: SIGTERM (what SLURM sends before SIGKILL at a time limit) or SIGINT (Ctrl-C)
// sets a flag that a run checks at every step boundary, so that it can write a checkpoint there
// and exit with kStoppedBySignal (support/AppSupport.h: 75) instead of losing the work since
// its last periodic checkpoint. A second signal of the same kind while the first is being handled
// ends the process at once (the default action), so that a stuck run can still be stopped.
#include <csignal>

namespace dysmal {

// Installs the handlers for SIGTERM and SIGINT (idempotent).
void install_stop_handlers();
// The flag the handlers set: 0, or the number of the signal that asked for the stop.
const volatile std::sig_atomic_t* stop_flag();
// Clears the flag (a program that runs several studies in one process: the Python package).
void reset_stop_flag();
// The signal's name ("SIGTERM", "SIGINT"; "signal N" otherwise).
const char* signal_name(int sig);

}  // namespace dysmal
