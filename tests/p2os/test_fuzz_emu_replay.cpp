// The emulator fuzz body (fuzz_emu.cpp) under g++ in test_p2os: a session using every command,
// then seeded random and mutated inputs. The libFuzzer run is `make fuzz` / `make fuzz-short`.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hal/p2os/codec.hpp"

int p2os_emu_fuzz_one(const std::uint8_t* data, std::size_t size);

namespace {
using namespace hal::p2os;

// A connected session (flags bit 4) with every command of the table, one packet per chunk.
std::vector<std::uint8_t> every_command_session(std::uint8_t flags) {
    std::vector<std::uint8_t> in{static_cast<std::uint8_t>(flags | 16)};
    auto add = [&](const std::uint8_t* p, std::size_t n) {
        in.push_back(static_cast<std::uint8_t>((n - 1) | (2 << 5)));
        in.insert(in.end(), p, p + n);
    };
    std::uint8_t b[32];
    const std::uint8_t ints[][2] = {{kSetA, 1}, {kSetV, 1}, {kMove, 1}, {kRotate, 1}, {kSetRV, 1}, {kVel, 1},
                                    {kHead, 1}, {kDHead, 1}, {kConfig, 1}, {kEncoder, 1}, {kRVel, 1},
                                    {kDcHead, 1}, {kSetRA, 1}, {kSonar, 1}, {kDigOut, 1}, {kVel2, 1},
                                    {kGripper, 1}, {kIoRequest, 1}, {kBumpStall, 1}, {kHostBaud, 1},
                                    {kBatteryInfo, 1}};
    std::int32_t v = -400;
    for (const auto& c : ints) {
        add(b, encode_int(b, sizeof b, c[0], v));
        v += 97;
    }
    for (std::uint8_t c : {kPulse, kSetO, kStop, kEStop, kOpen, kClose}) add(b, encode_cmd(b, sizeof b, c));
    add(b, encode_str(b, sizeof b, kPolling, "\x01\x09\x03", 3));
    add(b, encode_str(b, sizeof b, kSay, "\x05\x40", 2));
    return in;
}
}  // namespace

TEST(P2osEmuFuzzReplay, EveryCommandSessionAndRandomInputs) {
    for (const std::uint8_t flags : {0, 1, 2, 4, 7, 0x68, 0x6F}) {
        const auto in = every_command_session(flags);
        p2os_emu_fuzz_one(in.data(), in.size());
    }
    std::uint32_t x = 2463534242u;
    auto rnd = [&] {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        return x;
    };
    std::vector<std::uint8_t> in;
    const auto base = every_command_session(16);
    for (int n = 0; n < 3000; ++n) {
        if (n % 2 == 0) {  // mutated session
            in = base;
            for (int k = 0; k < 4; ++k) in[rnd() % in.size()] = static_cast<std::uint8_t>(rnd());
        } else {  // random bytes rich in headers
            in.assign(1 + rnd() % 200, 0);
            for (auto& c : in) c = static_cast<std::uint8_t>(rnd() % 4 == 0 ? 0xFA + rnd() % 2 : rnd());
        }
        in[0] = static_cast<std::uint8_t>(n % 8 == 0 ? in[0] | 0x68 : in[0] & 0x97);  // the field in 1 of 8
        p2os_emu_fuzz_one(in.data(), in.size());
    }
    SUCCEED() << "no abort in the fuzz body's checks";
}
