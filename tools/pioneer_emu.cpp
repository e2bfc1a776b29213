// pioneer_emu: a Pioneer 2-DX (P2OS) robot on a pseudo-terminal, optionally also on TCP
// 127.0.0.1:8101 like MobileSim, moving in the simulated field; with fault options for
// rehearsing the serial driver. Usage: pioneer_emu --help.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "hal/clock.hpp"
#include "hal/p2os/emulator.hpp"
#include "hal/sim/world.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

void usage(std::FILE* f) {
    std::fprintf(f,
        "usage: pioneer_emu [options]\n"
        "  --link PATH         keep a symlink PATH -> the pty slave (stable across --vanish)\n"
        "  --tcp [PORT]        also listen on 127.0.0.1:PORT (default 8101, as MobileSim)\n"
        "  --kinematic         built-in kinematic model instead of the simulated field\n"
        "  --seed N            world / fault random seed (default 1)\n"
        "  --name NAME         robot name in the SYNC2 reply (default emu-p2dx)\n"
        "  --no-rear-sonar     only the 8 front transducers fitted (default: 8 front + 8 rear)\n"
        "  --no-hostbaud       firmware without HOSTBAUD (CONFIG ResetBaud 0)\n"
        "  --hostbaud-fails    HOSTBAUD is taken but the robot stays at its speed\n"
        "  --log-packets       print every packet both ways, decoded, on stderr\n"
        "  --watchdog-ms N     P2OS watchdog (default 2000)\n"
        "  --baud B            the robot's baud: a host at another speed sees garbage\n"
        "  --drop F            fraction of robot->host bytes dropped (0..1)\n"
        "  --corrupt F         fraction of robot->host bytes with a bit flipped (0..1)\n"
        "  --faults-on-input   drop / corrupt host->robot bytes too\n"
        "  --garbage-ms N      a burst of random bytes every N ms\n"
        "  --garbage-bytes N   burst length (default 32, at most 256)\n"
        "  --mute-at S --mute-for S      stop answering S seconds after start, for S seconds\n"
        "  --vanish-at S --vanish-for S  the device disappears, then comes back on a new pty\n"
        "  --duration S        exit after S seconds (default: run until SIGINT / SIGTERM)\n"
        "  --status-ms N       pose line on stderr every N ms (default 1000, 0 = never)\n");
}

[[noreturn]] void bad(const char* opt, const char* val, const char* why) {
    std::fprintf(stderr, "pioneer_emu: %s %s: %s\n", opt, val ? val : "(missing)", why);
    std::exit(2);
}

double num(const char* opt, const char* val, double lo, double hi) {
    if (!val) bad(opt, val, "needs a value");
    char* end = nullptr;
    const double v = std::strtod(val, &end);
    if (end == val || *end != 0) bad(opt, val, "not a number");
    if (v < lo || v > hi) {
        char why[96];
        std::snprintf(why, sizeof why, "out of range [%g, %g]", lo, hi);
        bad(opt, val, why);
    }
    return v;
}

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    hal::p2os::EmulatorConfig ec;
    hal::p2os::EmulatorFaults faults;
    const char* link = nullptr;
    int tcp_port = 0;
    bool kinematic = false;
    std::uint64_t seed = 1;
    double mute_at = -1, mute_for = 0, vanish_at = -1, vanish_for = 0, duration = -1;
    double status_ms = 1000;
    bool log_packets = false;
};

// One fault option at argv[i] with its value v (i moves past the value): false when `a` is none.
bool parse_fault_option(const char* a, const char* v, int& i, Options& o) {
    using hal::Micros;
    auto take = [&] { ++i; return v; };
    hal::p2os::EmulatorFaults& faults = o.faults;
    if (!std::strcmp(a, "--hostbaud-fails")) {
        faults.hostbaud_fails = true;
    } else if (!std::strcmp(a, "--baud")) {
        const int b = static_cast<int>(num(a, v, 0, 1e7));
        if (b != 9600 && b != 19200 && b != 38400 && b != 57600 && b != 115200)
            bad(a, v, "use 9600 19200 38400 57600 115200");
        take();
        faults.expect_baud = b;
    } else if (!std::strcmp(a, "--drop")) {
        faults.drop_fraction = num(a, take(), 0, 1);
    } else if (!std::strcmp(a, "--corrupt")) {
        faults.corrupt_fraction = num(a, take(), 0, 1);
    } else if (!std::strcmp(a, "--faults-on-input")) {
        faults.faults_on_input = true;
    } else if (!std::strcmp(a, "--garbage-ms")) {
        faults.garbage_period_us = static_cast<Micros>(num(a, take(), 1, 1e6) * 1000);
    } else if (!std::strcmp(a, "--garbage-bytes")) {
        faults.garbage_bytes = static_cast<std::size_t>(num(a, take(), 1, 256));
    } else if (!std::strcmp(a, "--mute-at")) {
        o.mute_at = num(a, take(), 0, 1e6);
    } else if (!std::strcmp(a, "--mute-for")) {
        o.mute_for = num(a, take(), 0, 1e6);
    } else if (!std::strcmp(a, "--vanish-at")) {
        o.vanish_at = num(a, take(), 0, 1e6);
    } else if (!std::strcmp(a, "--vanish-for")) {
        o.vanish_for = num(a, take(), 0, 1e6);
    } else {
        return false;
    }
    return true;
}

// The command line into `o`: kGoOn, or the exit code (0 after --help, 2 for an unknown option;
// a bad value exits 2 in bad()).
int parse_options(int argc, char** argv, Options& o) {
    using hal::Micros;
    for (int i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
        auto take = [&] { ++i; return v; };
        if (!std::strcmp(a, "--help") || !std::strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (!std::strcmp(a, "--link")) {
            if (!v) bad(a, v, "needs a path");
            o.link = take();
        } else if (!std::strcmp(a, "--tcp")) {
            o.tcp_port = 8101;
            if (v && v[0] != '-') o.tcp_port = static_cast<int>(num(a, take(), 1, 65535));
        } else if (!std::strcmp(a, "--kinematic")) {
            o.kinematic = true;
        } else if (!std::strcmp(a, "--seed")) {
            o.seed = static_cast<std::uint64_t>(num(a, take(), 0, 4294967295.0));
        } else if (!std::strcmp(a, "--name")) {
            if (!v || std::strlen(v) >= sizeof o.ec.name) bad(a, v, "needs a name under 32 chars");
            std::snprintf(o.ec.name, sizeof o.ec.name, "%s", take());
        } else if (!std::strcmp(a, "--no-rear-sonar")) {
            o.ec.rear_sonar = false;
        } else if (!std::strcmp(a, "--no-hostbaud")) {
            o.ec.hostbaud_supported = false;
        } else if (!std::strcmp(a, "--log-packets")) {
            o.log_packets = true;
        } else if (!std::strcmp(a, "--watchdog-ms")) {
            o.ec.watchdog_us = static_cast<Micros>(num(a, take(), 100, 60000) * 1000);
        } else if (!std::strcmp(a, "--duration")) {
            o.duration = num(a, take(), 0, 1e7);
        } else if (!std::strcmp(a, "--status-ms")) {
            o.status_ms = num(a, take(), 0, 1e7);
        } else if (!parse_fault_option(a, v, i, o)) {
            std::fprintf(stderr, "pioneer_emu: unknown option %s (see --help)\n", a);
            return 2;
        }
    }
    o.faults.seed = static_cast<std::uint32_t>(o.seed ? o.seed : 1);
    return kGoOn;
}

// The simulated field the emulated robot drives in (none with --kinematic): false on a bad field.
bool make_world(const Options& o, hal::Micros t0, std::unique_ptr<hal::sim::World>& world) {
    if (o.kinematic) return true;
    hal::sim::WorldConfig wc;
    wc.seed = o.seed;
    wc.robot.watchdog_us = 3'600'000'000LL;  // the emulator's P2OS watchdog decides
    wc.robot.command_latency_us = 0;         // the serial line is the latency
    try {
        world = std::make_unique<hal::sim::World>(wc);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pioneer_emu: simulated field: %s\n", e.what());
        return false;
    }
    world->reset(o.seed, t0);
    return true;
}

void print_status(const hal::p2os::PioneerEmulator& emu, double t) {
    const auto& p = emu.pose();
    std::fprintf(stderr,
                 "pioneer_emu: %.1f s link=%d motors=%d x=%.0f y=%.0f th=%.3f v=%.0f "
                 "w=%.1f sips=%llu cmds=%llu wd=%llu\n",
                 t, static_cast<int>(emu.link()), emu.motors_enabled(), p.x_mm, p.y_mm,
                 p.theta_rad, p.trans_mm_s, p.rot_deg_s,
                 static_cast<unsigned long long>(emu.counters().sips_sent),
                 static_cast<unsigned long long>(emu.counters().packets_in),
                 static_cast<unsigned long long>(emu.counters().watchdog_trips));
}

// Steps the emulator until SIGINT / SIGTERM or --duration, muting and vanishing on schedule:
// the exit code (1 when the device cannot come back).
int serve(const Options& o, hal::p2os::PioneerEmulator& emu, hal::MonotonicClock& clock, hal::Micros t0) {
    using hal::Micros;
    Micros next_status = t0;
    bool muted = false, vanished = false;
    while (!g_stop) {
        const Micros now = clock.now_us();
        const double t = (now - t0) * 1e-6;
        if (o.duration >= 0 && t >= o.duration) break;
        const bool want_mute = o.mute_at >= 0 && t >= o.mute_at && t < o.mute_at + o.mute_for;
        if (want_mute != muted) {
            muted = want_mute;
            emu.faults().mute = muted;
            std::fprintf(stderr, "pioneer_emu: %.2f s: %s\n", t, muted ? "muted" : "answering again");
        }
        const bool want_gone = o.vanish_at >= 0 && t >= o.vanish_at && t < o.vanish_at + o.vanish_for;
        if (want_gone != vanished) {
            vanished = want_gone;
            if (vanished) {
                emu.vanish();
                std::fprintf(stderr, "pioneer_emu: %.2f s: device gone\n", t);
            } else if (emu.come_back()) {
                std::fprintf(stderr, "pioneer_emu: %.2f s: back on %s\n", t, emu.slave_path());
            } else {
                std::fprintf(stderr, "pioneer_emu: %s\n", emu.error());
                return 1;
            }
        }
        emu.step(now);
        if (o.status_ms > 0 && now >= next_status) {
            print_status(emu, t);
            next_status = now + static_cast<Micros>(o.status_ms * 1000);
        }
        // Every 2 ms: motion integration, the SIP clock, input latency well under a byte time
        // at 9600 baud (1 ms) times two.
        clock.sleep_until_us(now + 2000);
    }
    return 0;
}

// Diagnostics: what the clients sent, by command.
void print_diagnostics(const hal::p2os::PioneerEmulator& emu) {
    const hal::p2os::EmulatorCounters& c = emu.counters();
    std::fprintf(stderr, "pioneer_emu: commands:");
    for (int k = 0; k < 256; ++k)
        if (c.cmd_count[k]) std::fprintf(stderr, " %s(%d)=%llu", hal::p2os::emu_command_name(static_cast<std::uint8_t>(k)), k,
                                         static_cast<unsigned long long>(c.cmd_count[k]));
    std::fprintf(stderr, "\npioneer_emu: unsupported %llu, malformed %llu, ignored %llu, sessions %llu, tcp refused %llu, "
                 "hostbaud switches %llu, log lines suppressed %llu\n",
                 static_cast<unsigned long long>(c.unsupported), static_cast<unsigned long long>(c.bad_args),
                 static_cast<unsigned long long>(c.ignored_in_wait), static_cast<unsigned long long>(c.sessions),
                 static_cast<unsigned long long>(c.tcp_refused), static_cast<unsigned long long>(c.hostbaud_switches),
                 static_cast<unsigned long long>(c.log_suppressed));
}

// Opens the pty (and the TCP port), serves until the end, prints the diagnostics: the exit code.
int run(const Options& o) {
    using hal::Micros;
    hal::MonotonicClock clock;
    const Micros t0 = clock.now_us();
    std::unique_ptr<hal::sim::World> world;
    if (!make_world(o, t0, world)) return 1;
    hal::p2os::PioneerEmulator emu(o.ec);
    emu.faults() = o.faults;
    if (world) emu.attach_world(world.get());
    emu.set_log(stderr, o.log_packets, t0);
    if (!emu.open_pty(o.link)) {
        std::fprintf(stderr, "pioneer_emu: %s\n", emu.error());
        return 1;
    }
    if (o.tcp_port && !emu.listen_tcp(o.tcp_port)) {
        std::fprintf(stderr, "pioneer_emu: tcp: %s\n", emu.error());
        return 1;
    }
    std::printf("pty: %s\n", emu.slave_path());
    if (o.link) std::printf("link: %s\n", o.link);
    if (o.tcp_port) std::printf("tcp: 127.0.0.1:%d\n", o.tcp_port);
    std::fflush(stdout);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const int rc = serve(o, emu, clock, t0);
    if (rc != 0) return rc;
    print_diagnostics(emu);
    std::fprintf(stderr, "pioneer_emu: exit\n");
    return 0;
}
}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
