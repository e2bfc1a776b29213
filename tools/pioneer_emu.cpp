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
}  // namespace

int main(int argc, char** argv) {
    using hal::Micros;
    hal::p2os::EmulatorConfig ec;
    hal::p2os::EmulatorFaults faults;
    const char* link = nullptr;
    int tcp_port = 0;
    bool kinematic = false;
    std::uint64_t seed = 1;
    double mute_at = -1, mute_for = 0, vanish_at = -1, vanish_for = 0, duration = -1;
    double status_ms = 1000;
    bool log_packets = false;
    for (int i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
        auto take = [&] { ++i; return v; };
        if (!std::strcmp(a, "--help") || !std::strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (!std::strcmp(a, "--link")) {
            if (!v) bad(a, v, "needs a path");
            link = take();
        } else if (!std::strcmp(a, "--tcp")) {
            tcp_port = 8101;
            if (v && v[0] != '-') tcp_port = static_cast<int>(num(a, take(), 1, 65535));
        } else if (!std::strcmp(a, "--kinematic")) {
            kinematic = true;
        } else if (!std::strcmp(a, "--seed")) {
            seed = static_cast<std::uint64_t>(num(a, take(), 0, 4294967295.0));
        } else if (!std::strcmp(a, "--name")) {
            if (!v || std::strlen(v) >= sizeof ec.name) bad(a, v, "needs a name under 32 chars");
            std::snprintf(ec.name, sizeof ec.name, "%s", take());
        } else if (!std::strcmp(a, "--no-rear-sonar")) {
            ec.rear_sonar = false;
        } else if (!std::strcmp(a, "--no-hostbaud")) {
            ec.hostbaud_supported = false;
        } else if (!std::strcmp(a, "--hostbaud-fails")) {
            faults.hostbaud_fails = true;
        } else if (!std::strcmp(a, "--log-packets")) {
            log_packets = true;
        } else if (!std::strcmp(a, "--watchdog-ms")) {
            ec.watchdog_us = static_cast<Micros>(num(a, take(), 100, 60000) * 1000);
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
            mute_at = num(a, take(), 0, 1e6);
        } else if (!std::strcmp(a, "--mute-for")) {
            mute_for = num(a, take(), 0, 1e6);
        } else if (!std::strcmp(a, "--vanish-at")) {
            vanish_at = num(a, take(), 0, 1e6);
        } else if (!std::strcmp(a, "--vanish-for")) {
            vanish_for = num(a, take(), 0, 1e6);
        } else if (!std::strcmp(a, "--duration")) {
            duration = num(a, take(), 0, 1e7);
        } else if (!std::strcmp(a, "--status-ms")) {
            status_ms = num(a, take(), 0, 1e7);
        } else {
            std::fprintf(stderr, "pioneer_emu: unknown option %s (see --help)\n", a);
            return 2;
        }
    }
    faults.seed = static_cast<std::uint32_t>(seed ? seed : 1);

    hal::MonotonicClock clock;
    const Micros t0 = clock.now_us();
    std::unique_ptr<hal::sim::World> world;
    if (!kinematic) {
        hal::sim::WorldConfig wc;
        wc.seed = seed;
        wc.robot.watchdog_us = 3'600'000'000LL;  // the emulator's P2OS watchdog decides
        wc.robot.command_latency_us = 0;         // the serial line is the latency
        try {
            world = std::make_unique<hal::sim::World>(wc);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "pioneer_emu: simulated field: %s\n", e.what());
            return 1;
        }
        world->reset(seed, t0);
    }
    hal::p2os::PioneerEmulator emu(ec);
    emu.faults() = faults;
    if (world) emu.attach_world(world.get());
    emu.set_log(stderr, log_packets, t0);
    if (!emu.open_pty(link)) {
        std::fprintf(stderr, "pioneer_emu: %s\n", emu.error());
        return 1;
    }
    if (tcp_port && !emu.listen_tcp(tcp_port)) {
        std::fprintf(stderr, "pioneer_emu: tcp: %s\n", emu.error());
        return 1;
    }
    std::printf("pty: %s\n", emu.slave_path());
    if (link) std::printf("link: %s\n", link);
    if (tcp_port) std::printf("tcp: 127.0.0.1:%d\n", tcp_port);
    std::fflush(stdout);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    Micros next_status = t0;
    bool muted = false, vanished = false;
    while (!g_stop) {
        const Micros now = clock.now_us();
        const double t = (now - t0) * 1e-6;
        if (duration >= 0 && t >= duration) break;
        const bool want_mute = mute_at >= 0 && t >= mute_at && t < mute_at + mute_for;
        if (want_mute != muted) {
            muted = want_mute;
            emu.faults().mute = muted;
            std::fprintf(stderr, "pioneer_emu: %.2f s: %s\n", t, muted ? "muted" : "answering again");
        }
        const bool want_gone = vanish_at >= 0 && t >= vanish_at && t < vanish_at + vanish_for;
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
        if (status_ms > 0 && now >= next_status) {
            const auto& p = emu.pose();
            std::fprintf(stderr,
                         "pioneer_emu: %.1f s link=%d motors=%d x=%.0f y=%.0f th=%.3f v=%.0f "
                         "w=%.1f sips=%llu cmds=%llu wd=%llu\n",
                         t, static_cast<int>(emu.link()), emu.motors_enabled(), p.x_mm, p.y_mm,
                         p.theta_rad, p.trans_mm_s, p.rot_deg_s,
                         static_cast<unsigned long long>(emu.counters().sips_sent),
                         static_cast<unsigned long long>(emu.counters().packets_in),
                         static_cast<unsigned long long>(emu.counters().watchdog_trips));
            next_status = now + static_cast<Micros>(status_ms * 1000);
        }
        // Every 2 ms: motion integration, the SIP clock, input latency well under a byte time
        // at 9600 baud (1 ms) times two.
        clock.sleep_until_us(now + 2000);
    }
    // Diagnostics: what the clients sent, by command.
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
    std::fprintf(stderr, "pioneer_emu: exit\n");
    return 0;
}
