// Receiver: rescan after a false header, count limits, bad checksums, error counters, and a
// randomised stream of garbage interleaved with valid packets.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/receiver.hpp"

using namespace hal::p2os;
using Bytes = std::vector<std::uint8_t>;

namespace {
Bytes packet(const Bytes& body) {
    std::uint8_t b[kMaxPacket];
    const std::size_t n = frame(b, sizeof b, body.data(), body.size());
    return Bytes(b, b + n);
}

std::vector<Bytes> receive(Receiver& rx, const Bytes& stream, std::size_t chunk = 0) {
    std::vector<Bytes> got;
    auto sink = [&](const PacketView& p) { got.emplace_back(p.data, p.data + p.n); };
    if (chunk == 0) chunk = stream.size();
    for (std::size_t i = 0; i < stream.size(); i += chunk)
        rx.feed(stream.data() + i, std::min(chunk, stream.size() - i), sink);
    return got;
}

Bytes cat(std::initializer_list<Bytes> parts) {
    Bytes out;
    for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
}
}  // namespace

TEST(P2osReceiver, DeliversPacketsSplitAtEveryByte) {
    const Bytes a = packet({0x32, 1, 2, 3}), b = packet({0x33, 9});
    Receiver rx;
    const auto got = receive(rx, cat({a, b}), 1);
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0], (Bytes{0x32, 1, 2, 3}));
    EXPECT_EQ(got[1], (Bytes{0x33, 9}));
    EXPECT_EQ(rx.counters().packets_ok, 2u);
    EXPECT_EQ(rx.counters().bytes_skipped, 0u);
}

TEST(P2osReceiver, FalseHeaderDoesNotCostTheNextPacket) {
    // A false header whose count swallows the start of a genuine packet: a receiver that goes
    // back to hunting after the swallowed bytes (as ARIA does) loses the genuine one.
    const Bytes good = packet({0x32, 10, 20, 30, 40});
    const Bytes stream = cat({{0xFA, 0xFB, 0x06, 0x11}, good});
    Receiver rx;
    const auto got = receive(rx, stream);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0], (Bytes{0x32, 10, 20, 30, 40}));
    EXPECT_EQ(rx.counters().bad_checksum, 1u);
    EXPECT_EQ(rx.counters().bytes_skipped, 4u);
}

TEST(P2osReceiver, RejectsCountAbove200AndBelow3) {
    const Bytes good = packet({0x33, 1});
    Receiver rx;
    const auto got = receive(rx, cat({{0xFA, 0xFB, 201}, {0xFA, 0xFB, 2}, good}));
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(rx.counters().bad_count, 2u);
    EXPECT_EQ(rx.counters().bytes_skipped, 6u);
}

TEST(P2osReceiver, CorruptedCountDoesNotHoldUpLaterPackets) {
    Bytes hit = packet({0x32, 1, 2, 3, 4, 5});
    hit[2] = 200;  // count byte corrupted: the candidate would need 200 more bytes
    const Bytes next = packet({0x32, 6, 7});
    Receiver rx;
    const auto got = receive(rx, cat({hit, next}));
    ASSERT_EQ(got.size(), 1u);  // delivered now, not 200 bytes later
    EXPECT_EQ(got[0], (Bytes{0x32, 6, 7}));
    EXPECT_EQ(rx.counters().preempted, 1u);
    EXPECT_EQ(rx.pending_bytes(), 0u);
}

TEST(P2osReceiver, AcceptsCountAbove127) {
    Bytes body(198, 0x55);  // count 200: a receiver reading count as signed char rejects it
    body[0] = 0x32;
    const Bytes p = packet(body);
    ASSERT_EQ(p[2], 200);
    Receiver rx;
    const auto got = receive(rx, p, 7);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0], body);
}

TEST(P2osReceiver, BadChecksumIsCountedAndSkipped) {
    Bytes bad = packet({0x32, 1, 2});
    bad.back() ^= 0x01;
    const Bytes good = packet({0x32, 3, 4});
    Receiver rx;
    const auto got = receive(rx, cat({bad, good}));
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0], (Bytes{0x32, 3, 4}));
    EXPECT_EQ(rx.counters().bad_checksum, 1u);
    EXPECT_EQ(rx.counters().bytes_skipped, bad.size());
    EXPECT_EQ(rx.counters().bytes_in, bad.size() + good.size());
}

TEST(P2osReceiver, ResetDropsPartialPacket) {
    const Bytes p = packet({0x32, 1, 2, 3});
    Receiver rx;
    receive(rx, Bytes(p.begin(), p.begin() + 4));
    EXPECT_EQ(rx.pending_bytes(), 4u);
    rx.reset();
    EXPECT_EQ(rx.pending_bytes(), 0u);
    EXPECT_EQ(rx.counters().bytes_skipped, 4u);
    EXPECT_EQ(receive(rx, p).size(), 1u);
}

// Random garbage (rich in 0xFA 0xFB so false headers are common) between valid packets: every
// packet not overlapped by garbage comes out, in order, and the counters add up.
TEST(P2osReceiver, RecoversEveryPacketFromGarbageInterleavedStream) {
    std::mt19937 rng(20261213);
    for (int round = 0; round < 20; ++round) {
        Bytes stream;
        std::vector<Bytes> sent;
        std::size_t packet_bytes = 0;
        for (int i = 0; i < 300; ++i) {
            const int g = static_cast<int>(rng() % 40);
            for (int k = 0; k < g; ++k) {
                const std::uint32_t r = rng() % 10;
                stream.push_back(r < 2 ? 0xFA : r < 4 ? 0xFB : static_cast<std::uint8_t>(rng()));
            }
            Bytes body(1 + rng() % 120);
            for (auto& b : body) b = static_cast<std::uint8_t>(rng());
            const Bytes p = packet(body);
            stream.insert(stream.end(), p.begin(), p.end());
            sent.push_back(body);
            packet_bytes += p.size();
        }
        Receiver rx;
        const auto got = receive(rx, stream, 1 + rng() % 300);
        // A false header in garbage could by chance carry a matching checksum (1 in 65536);
        // then it would be an extra packet. Everything sent must be there, in order.
        std::size_t j = 0;
        for (const auto& g : got)
            if (j < sent.size() && g == sent[j]) ++j;
        EXPECT_EQ(j, sent.size()) << "round " << round;
        EXPECT_EQ(got.size(), sent.size()) << "round " << round;
        const RxCounters& c = rx.counters();
        EXPECT_EQ(c.packets_ok, got.size());
        EXPECT_EQ(c.bytes_in, stream.size());
        EXPECT_EQ(c.bytes_skipped + packet_bytes + rx.pending_bytes(), stream.size());
        EXPECT_GT(c.bad_count + c.bad_checksum, 0u);
    }
}
