// p2os_drive: bring-up check for a Pioneer (or pioneer_emu) over the real serial driver at the
// firmware's 17 Hz: connect, print identity and odometry, drive one setpoint for a while, then
// zero, ENABLE 0 and CLOSE. Ctrl-C stops the robot at once. Usage: p2os_drive --help.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hal/clock.hpp"
#include "hal/p2os/driver.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

[[noreturn]] void bad(const char* opt, const char* val, const char* why) {
    std::fprintf(stderr, "p2os_drive: %s %s: %s\n", opt, val ? val : "(missing)", why);
    std::exit(2);
}

long num(const char* opt, const char* val, long lo, long hi) {
    if (!val) bad(opt, val, "needs a value");
    char* end = nullptr;
    const long v = std::strtol(val, &end, 10);
    if (end == val || *end != 0) bad(opt, val, "not an integer");
    if (v < lo || v > hi) bad(opt, val, "out of range");
    return v;
}

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    hal::p2os::P2osConfig cfg;
    hal::BaseCommand cmd;
    long seconds = 2;
};

// The command line into `o`: kGoOn, or the exit code (0 after --help, 2 for an unknown option;
// a bad value exits 2 in bad()).
int parse_options(int argc, char** argv, Options& o) {
    hal::p2os::P2osConfig& cfg = o.cfg;
    for (int i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
        if (!std::strcmp(a, "--help") || !std::strcmp(a, "-h")) {
            std::printf(
                "usage: p2os_drive --port DEV [--baud B] [--try-bauds] [--switch-baud B] [--vel2]\n"
                "                  [--sonar off|front|rear|both] [--trans MM_S] [--rot DEG_S] [--seconds S]\n"
                "  defaults: --baud 9600 --switch-baud 0 (stay) --sonar off --trans 0 --rot 0 --seconds 2\n"
                "  (lift the wheels first)\n");
            return 0;
        } else if (!std::strcmp(a, "--port")) {
            if (!v || std::strlen(v) >= sizeof cfg.port) bad(a, v, "needs a device path");
            std::snprintf(cfg.port, sizeof cfg.port, "%s", v);
            ++i;
        } else if (!std::strcmp(a, "--baud")) {
            cfg.baud = static_cast<int>(num(a, v, 1, 10'000'000));
            ++i;
        } else if (!std::strcmp(a, "--switch-baud")) {
            cfg.switch_baud = static_cast<int>(num(a, v, 0, 10'000'000));
            ++i;
        } else if (!std::strcmp(a, "--sonar")) {
            const char* names[] = {"off", "front", "rear", "both"};
            int k = 0;
            while (k < 4 && !(v && !std::strcmp(v, names[k]))) ++k;
            if (k == 4) bad(a, v, "use off, front, rear or both");
            cfg.sonar_arrays = static_cast<std::uint8_t>(k);
            ++i;
        } else if (!std::strcmp(a, "--try-bauds")) {
            cfg.try_other_bauds = true;
        } else if (!std::strcmp(a, "--vel2")) {
            cfg.use_vel2 = true;
        } else if (!std::strcmp(a, "--trans")) {
            o.cmd.trans_mm_s = static_cast<std::int32_t>(num(a, v, -750, 750));
            ++i;
        } else if (!std::strcmp(a, "--rot")) {
            o.cmd.rot_deg_s = static_cast<std::int32_t>(num(a, v, -100, 100));
            ++i;
        } else if (!std::strcmp(a, "--seconds")) {
            o.seconds = num(a, v, 0, 600);
            ++i;
        } else {
            std::fprintf(stderr, "p2os_drive: unknown option %s (see --help)\n", a);
            return 2;
        }
    }
    return kGoOn;
}

// The robot's identity and (when it answered CONFIG) its configuration.
void print_connected(const hal::p2os::P2osDriver& drv) {
    const auto& id = drv.identity();
    std::printf("connected: name=%s class=%s subclass=%s baud=%d\n", id.name,
                id.robot_class, id.subclass, drv.baud());
    if (drv.has_robot_config()) {
        const auto& rc_ = drv.robot_config();
        std::printf("config: serial=%s firmware=%s TransVelMax=%u (top %u) RotVelMax=%u (top %u) "
                    "TransAcc=%u TransDecel=%u RotAcc=%u RotDecel=%u TransKP/KV/KI=%u/%u/%u "
                    "RotKP/KV/KI=%u/%u/%u ResetBaud=%u sonar front=%u rear=%u\n",
                    rc_.serial, rc_.firmware_version, rc_.trans_vel_max, rc_.trans_vel_top,
                    rc_.rot_vel_max, rc_.rot_vel_top, rc_.trans_acc, rc_.trans_decel, rc_.rot_acc,
                    rc_.rot_decel, rc_.trans_kp, rc_.trans_kv, rc_.trans_ki, rc_.rot_kp, rc_.rot_kv,
                    rc_.rot_ki, rc_.reset_baud, rc_.front_sonar, rc_.rear_sonar);
    } else {
        std::printf("config: no answer to CONFIG; limits from the command line\n");
    }
}

void print_odometry(const Options& o, double t_s, hal::BaseStatus s, const hal::BaseState& st) {
    std::printf("t=%.2f link=%s x=%.0f y=%.0f th=%.3f L=%d R=%d batt=%.1f stall=%d%d", t_s,
                hal::base_status_name(s), st.x_mm, st.y_mm, st.theta_rad, st.left_mm_s,
                st.right_mm_s, st.battery_v, st.left_stall, st.right_stall);
    if (o.cfg.sonar_arrays) {
        std::printf(" sonar mm:");
        for (int k = 0; k < hal::BaseState::kSonars; ++k) std::printf(" %u", st.sonar_mm[k]);
    }
    std::printf("\n");
}

// Connects (5 s at most), then drives the setpoint for --seconds at the driver's cycle: the exit
// code (1 when the robot never answered).
int drive(const Options& o, hal::MonotonicClock& clock, hal::p2os::P2osDriver& drv, hal::Micros t,
          hal::BaseState& st) {
    using hal::Micros;
    const Micros period = o.cfg.cycle_us;
    const Micros connect_deadline = t + 5'000'000;
    Micros drive_until = -1, next_print = t;
    for (;; t += period) {
        clock.sleep_until_us(t);
        const Micros now = clock.now_us();
        const hal::BaseStatus s = drv.poll(st, now);
        if (g_stop) break;
        if (drive_until < 0) {
            if (s == hal::BaseStatus::ok) {
                print_connected(drv);
                drive_until = now + o.seconds * 1'000'000;
            } else if (now > connect_deadline) {
                std::fprintf(stderr, "p2os_drive: no connection in 5 s (state %s): %s\n",
                             hal::p2os::link_state_name(drv.state()),
                             drv.error()[0] ? drv.error() : "no answer to SYNC0");
                return 1;
            }
            drv.command(hal::BaseCommand{}, now);
            continue;
        }
        if (now >= drive_until) break;
        drv.command(o.cmd, now);
        if (now >= next_print) {
            print_odometry(o, (now - (drive_until - o.seconds * 1'000'000)) * 1e-6, s, st);
            next_print = now + 500'000;
        }
    }
    return 0;
}

// Zero, ENABLE 0 and CLOSE (1 s at most), then the link's counters.
void shut_down(hal::MonotonicClock& clock, hal::p2os::P2osDriver& drv, hal::BaseState& st) {
    using hal::Micros;
    const Micros t_end = clock.now_us();
    drv.stop(t_end);
    drv.begin_shutdown(t_end);
    while (!drv.done() && clock.now_us() - t_end < 1'000'000) {
        clock.sleep_until_us(clock.now_us() + 10'000);
        drv.poll(st, clock.now_us());
    }
    const auto& c = drv.counters();
    const auto& r = drv.rx_counters();
    std::printf("sips=%llu bad_checksum=%llu bad_count=%llu link_losses=%llu (timeout %llu, port lost %llu, "
                "resync %llu) baud=%d switches=%llu reverts=%llu max_bytes_per_cycle=%llu (budget %lld)\n",
                static_cast<unsigned long long>(c.sips), static_cast<unsigned long long>(r.bad_checksum),
                static_cast<unsigned long long>(r.bad_count), static_cast<unsigned long long>(c.link_loss_total()),
                static_cast<unsigned long long>(c.link_losses), static_cast<unsigned long long>(c.port_losses),
                static_cast<unsigned long long>(c.resyncs), drv.baud(),
                static_cast<unsigned long long>(c.baud_switches), static_cast<unsigned long long>(c.baud_reverts),
                static_cast<unsigned long long>(c.max_tx_bytes_per_call),
                static_cast<long long>(drv.cycle_budget_bytes()));
}

int run(const Options& o) {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    hal::MonotonicClock clock;
    hal::p2os::P2osDriver drv(o.cfg);
    const hal::Micros t = clock.now_us();
    if (!drv.open(t)) {
        std::fprintf(stderr, "p2os_drive: %s\n", drv.error());
        return 2;
    }
    hal::BaseState st;
    const int rc = drive(o, clock, drv, t, st);
    shut_down(clock, drv, st);
    return rc;
}
}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
