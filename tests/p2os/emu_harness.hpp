// A PioneerEmulator driven on simulated time without any device: commands go in through feed(),
// everything it sends comes back through the output sink as parsed packets.
#pragma once
#include <cstdint>
#include <cstring>
#include <vector>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/emulator.hpp"
#include "hal/p2os/receiver.hpp"
#include "hal/p2os/sip.hpp"

namespace p2os_test {

using hal::Micros;
using namespace hal::p2os;

struct Packet {
    std::vector<std::uint8_t> body;
    Micros t_us;
};

struct EmuHarness {
    explicit EmuHarness(const EmulatorConfig& ec = EmulatorConfig{}) : emu(ec) {
        emu.set_output_sink(&EmuHarness::sink, this);
    }
    static void sink(void* ctx, const std::uint8_t* b, std::size_t n) {
        auto* h = static_cast<EmuHarness*>(ctx);
        h->rx.feed(b, n, [&](const PacketView& p) { h->out.push_back({{p.data, p.data + p.n}, h->t}); });
    }
    void put(const std::uint8_t* pkt, std::size_t n) { emu.feed(pkt, n, t); }
    void cmd(std::uint8_t c) {
        std::uint8_t b[8];
        put(b, encode_cmd(b, sizeof b, c));
    }
    void cmd_int(std::uint8_t c, std::int32_t v) {
        std::uint8_t b[12];
        put(b, encode_int(b, sizeof b, c, v));
    }
    void cmd_str(std::uint8_t c, const char* s, std::size_t len) {
        std::uint8_t b[220];
        put(b, encode_str(b, sizeof b, c, s, len));
    }
    // Steps every 2 ms for us microseconds; with keepalive a PULSE every 500 ms, as a client
    // feeds the 2 s watchdog.
    void run(Micros us) {
        const Micros end = t + us;
        while (t < end) {
            t += 2000;
            if (keepalive && t - last_pulse >= 500'000) {
                cmd(kPulse);
                last_pulse = t;
            }
            emu.step(t);
        }
    }
    bool keepalive = true;
    Micros last_pulse = 0;
    // SYNC0-2, OPEN, ENABLE 1: connected with the motors on.
    void connect() {
        emu.step(t);
        cmd(kSync0);
        cmd(kSync1);
        cmd(kSync2);
        cmd(kOpen);
        cmd_int(kEnable, 1);
        run(2000);
    }
    // The packets of one type received since index from.
    std::vector<Packet> of_type(std::uint8_t type, std::size_t from = 0) const {
        std::vector<Packet> r;
        for (std::size_t i = from; i < out.size(); ++i)
            if (!out[i].body.empty() && out[i].body[0] == type) r.push_back(out[i]);
        return r;
    }
    // The newest SIP, parsed.
    Sip last_sip() const {
        Sip s;
        for (std::size_t i = out.size(); i-- > 0;) {
            const auto& b = out[i].body;
            if (!b.empty() && (b[0] == kSipStopped || b[0] == kSipMoving)) {
                parse_sip(b.data(), b.size(), s);
                break;
            }
        }
        return s;
    }

    PioneerEmulator emu;
    Receiver rx;
    std::vector<Packet> out;
    Micros t = 1'000'000;
};

}  // namespace p2os_test
