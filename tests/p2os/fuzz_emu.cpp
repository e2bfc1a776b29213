// libFuzzer target for the emulator's command parser and dispatch: arbitrary bytes into a
// PioneerEmulator (fed in chunks the input chooses, simulated time advancing between them, with
// or without the simulated field (flag bits 3, 5, 6 all set), after a valid handshake or not), checking what it sends back
// (every packet framed and parseable, SIPs within the limits) and its state (finite pose, speeds
// within the caps, counters adding up). Built by `make fuzz` / `make fuzz-short` with clang
// -fsanitize=fuzzer,address,undefined; the entry point exists only with -DP2OS_EMU_FUZZ_MAIN,
// and test_p2os replays inputs through p2os_emu_fuzz_one() with g++.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/config_packet.hpp"
#include "hal/p2os/emulator.hpp"
#include "hal/p2os/receiver.hpp"
#include "hal/p2os/sip.hpp"
#include "hal/sim/world.hpp"

int p2os_emu_fuzz_one(const std::uint8_t* data, std::size_t size);

namespace {
using namespace hal::p2os;

void check(bool ok) {
    if (!ok) std::abort();
}

struct Out {
    Receiver rx;
    std::uint64_t packets = 0;
};

void on_output(void* ctx, const std::uint8_t* b, std::size_t n) {
    auto* o = static_cast<Out*>(ctx);
    o->rx.feed(b, n, [&](const PacketView& p) {
        ++o->packets;
        check(p.n >= 1 && p.n <= kMaxCount - 2);
        const std::uint8_t type = p.data[0];
        if (type == kSipStopped || type == kSipMoving) {
            Sip s;
            check(parse_sip(p.data, p.n, s) == SipStatus::ok);
            check(s.sonar_count <= kP2dxSonars);
            for (int k = 0; k < s.sonar_count; ++k) {
                check(s.sonar_number[k] < kP2dxSonars);
                check(s.sonar_range[k] * 0.268 <= kSonarMaxRangeMm + 1);
            }
        } else if (type == kConfigPacket) {
            RobotConfigPacket c;
            check(parse_config_body(p.data, p.n, c) && c.fields == kConfigFields);
        }
    });
    // The emulator frames whole packets: nothing is left over between writes.
    check(o->rx.pending_bytes() == 0);
}

hal::sim::World& world() {
    static hal::sim::World* w = [] {
        hal::sim::WorldConfig wc;
        wc.robot.watchdog_us = 3'600'000'000LL;
        wc.robot.command_latency_us = 0;
        return new hal::sim::World(wc);
    }();
    return *w;
}

void feed_cmd(PioneerEmulator& emu, std::uint8_t cmd, hal::Micros t) {
    std::uint8_t b[8];
    emu.feed(b, encode_cmd(b, sizeof b, cmd), t);
}
}  // namespace

int p2os_emu_fuzz_one(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::uint8_t flags = data[0];
    EmulatorConfig ec;
    ec.rear_sonar = flags & 1;
    ec.hostbaud_supported = flags & 2;
    ec.answers_config = !(flags & 4);
    PioneerEmulator emu(ec);
    Out out;
    emu.set_output_sink(&on_output, &out);
    hal::Micros t = 0;
    const bool field = (flags & 0x68) == 0x68;  // 1 input in 8: the field's physics cost most
    if (field) {
        world().reset(1, t);
        emu.attach_world(&world());
    }
    emu.step(t);
    if (flags & 16) {  // start connected, so commands reach the dispatch at once
        for (std::uint8_t c : {kSync0, kSync1, kSync2, kOpen}) feed_cmd(emu, c, t);
        std::uint8_t b[12];
        emu.feed(b, encode_int(b, sizeof b, kEnable, 1), t);
    }
    std::size_t i = 1;
    while (i < size) {
        const std::uint8_t k = data[i++];
        const std::size_t len = std::min<std::size_t>(size - i, (k & 31u) + 1);
        emu.feed(data + i, len, t);
        i += len;
        t += (k >> 5) * 15'000 + 1'000;  // 1 to 106 ms
        emu.step(t);
        const EmulatorPose& p = emu.pose();
        check(std::isfinite(p.x_mm) && std::isfinite(p.y_mm) && std::isfinite(p.theta_rad));
        if (!field) {
            check(std::fabs(p.trans_mm_s) <= ec.max_trans_mm_s + 1e-6);
            check(std::fabs(p.rot_deg_s) <= ec.max_rot_deg_s + 1e-6);
        }
        check(emu.max_trans_mm_s() <= ec.max_trans_mm_s && emu.max_rot_deg_s() <= ec.max_rot_deg_s);
    }
    std::uint64_t sum = 0;
    for (std::uint64_t c : emu.counters().cmd_count) sum += c;
    check(sum == emu.counters().packets_in);
    check(emu.counters().sips_sent <= out.packets);
    return 0;
}

#ifdef P2OS_EMU_FUZZ_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return p2os_emu_fuzz_one(data, size);
}
#endif
