// Stop signals of the onboard binary: SIGINT, SIGTERM, SIGHUP and SIGQUIT ask the loop to stop
// (it then commands the safe state, prints the stats and exits 0); SIGPIPE is ignored, so a
// closed telemetry pipe or socket is an error return, never a death with the motors running.
#pragma once
#include <csignal>

namespace fw {

// Installs the handlers (sigaction, no SA_RESTART: a sleeping loop wakes at once). The handler
// stores the signal number in *flag; the executive checks it once per cycle.
void install_stop_signals(volatile std::sig_atomic_t* flag);
// "SIGHUP" for SIGHUP, ... ("signal N" for others).
const char* stop_signal_name(int sig);

}  // namespace fw
