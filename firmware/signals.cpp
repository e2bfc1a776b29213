// Stop-signal handlers: async-signal-safe (one store to a sig_atomic_t).
#include "firmware/signals.hpp"

#include <cstring>
#include <initializer_list>

namespace fw {
namespace {
volatile std::sig_atomic_t* g_flag = nullptr;
void on_stop_signal(int sig) {
    if (g_flag) *g_flag = sig;
}
}  // namespace

void install_stop_signals(volatile std::sig_atomic_t* flag) {
    g_flag = flag;
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&sa.sa_mask, s);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaction(s, &sa, nullptr);
    struct sigaction ign;
    std::memset(&ign, 0, sizeof ign);
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    sigaction(SIGPIPE, &ign, nullptr);
}

const char* stop_signal_name(int sig) {
    switch (sig) {
        case SIGINT: return "SIGINT";
        case SIGTERM: return "SIGTERM";
        case SIGHUP: return "SIGHUP";
        case SIGQUIT: return "SIGQUIT";
        default: return "signal";
    }
}

}  // namespace fw
