// P2OS codec against the fact sheet's test vectors, plus argument range and VEL2 round trips.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hal/p2os/codec.hpp"

using namespace hal::p2os;

namespace {
std::vector<std::uint8_t> bytes(const std::uint8_t* b, std::size_t n) { return {b, b + n}; }
using V = std::vector<std::uint8_t>;
}  // namespace

TEST(P2osCodec, SyncPacketsMatchFactSheet) {
    std::uint8_t b[16];
    EXPECT_EQ(bytes(b, encode_cmd(b, sizeof b, kSync0)), (V{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00}));
    EXPECT_EQ(bytes(b, encode_cmd(b, sizeof b, kSync1)), (V{0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01}));
    EXPECT_EQ(bytes(b, encode_cmd(b, sizeof b, kSync2)), (V{0xFA, 0xFB, 0x03, 0x02, 0x00, 0x02}));
}

TEST(P2osCodec, IntCommandsMatchFactSheet) {
    std::uint8_t b[16];
    EXPECT_EQ(bytes(b, encode_int(b, sizeof b, kEnable, 1)),
              (V{0xFA, 0xFB, 0x06, 0x04, 0x3B, 0x01, 0x00, 0x05, 0x3B}));
    EXPECT_EQ(bytes(b, encode_int(b, sizeof b, kVel, 300)),
              (V{0xFA, 0xFB, 0x06, 0x0B, 0x3B, 0x2C, 0x01, 0x37, 0x3C}));
    EXPECT_EQ(bytes(b, encode_int(b, sizeof b, kVel, -300)),
              (V{0xFA, 0xFB, 0x06, 0x0B, 0x1B, 0x2C, 0x01, 0x37, 0x1C}));
    EXPECT_EQ(bytes(b, encode_int(b, sizeof b, kRVel, -20)),
              (V{0xFA, 0xFB, 0x06, 0x15, 0x1B, 0x14, 0x00, 0x29, 0x1B}));
}

TEST(P2osCodec, Vel2MatchesFactSheet) {
    std::uint8_t b[16];
    EXPECT_EQ(bytes(b, encode_vel2(b, sizeof b, -10, 10)),
              (V{0xFA, 0xFB, 0x06, 0x20, 0x1B, 0xF6, 0x09, 0x16, 0x24}));
}

TEST(P2osCodec, Vel2RoundTripsEveryWheelPair) {
    std::uint8_t b[16];
    for (int l = -128; l <= 127; ++l) {
        for (int r = -128; r <= 127; ++r) {
            const std::size_t n = encode_vel2(b, sizeof b, l, r);
            ASSERT_EQ(n, 9u);
            std::int32_t v = 0, dl = 0, dr = 0;
            ASSERT_EQ(decode_int_arg(b + 4, 3, v), ArgStatus::ok);
            decode_vel2(v, dl, dr);
            ASSERT_EQ(dl, l) << "r=" << r;
            ASSERT_EQ(dr, r) << "l=" << l;
        }
    }
    EXPECT_EQ(encode_vel2(b, sizeof b, 128, 0), 0u);
    EXPECT_EQ(encode_vel2(b, sizeof b, 0, -129), 0u);
}

TEST(P2osCodec, ChecksumXorsOddLastByte) {
    const std::uint8_t even[] = {0x12, 0x34, 0x56, 0x78};
    EXPECT_EQ(checksum(even, 4), 0x12 * 256 + 0x34 + 0x56 * 256 + 0x78);
    const std::uint8_t odd[] = {0x12, 0x34, 0x56};
    EXPECT_EQ(checksum(odd, 3), (0x1234) ^ 0x56);
    const std::uint8_t wrap[] = {0xFF, 0xFF, 0x00, 0x02};
    EXPECT_EQ(checksum(wrap, 4), 0x0001);  // 16-bit wrap-around
}

TEST(P2osCodec, IntRangeAndRoomAreChecked) {
    std::uint8_t b[16];
    EXPECT_EQ(encode_int(b, sizeof b, kVel, 65535), 9u);
    EXPECT_EQ(encode_int(b, sizeof b, kVel, 65536), 0u);
    EXPECT_EQ(encode_int(b, sizeof b, kVel, -65536), 0u);
    EXPECT_EQ(encode_int(b, 8, kVel, 1), 0u);  // no room
    std::int32_t v = 0;
    EXPECT_EQ(decode_int_arg(b + 4, 2, v), ArgStatus::missing);
    const std::uint8_t badtype[] = {0x2B, 1, 0};
    EXPECT_EQ(decode_int_arg(badtype, 3, v), ArgStatus::bad_type);
}

TEST(P2osCodec, StringCommandCarriesLengthAndNul) {
    std::uint8_t b[64];
    const std::size_t n = encode_str(b, sizeof b, kSay, "hi", 2);
    ASSERT_EQ(n, 3u + 1 + 1 + 1 + 2 + 1 + 2);
    EXPECT_EQ(b[2], n - 3);
    EXPECT_EQ(b[3], kSay);
    EXPECT_EQ(b[4], kArgStr);
    EXPECT_EQ(b[5], 2);
    EXPECT_EQ(b[6], 'h');
    EXPECT_EQ(b[8], 0);
    const std::uint16_t c = checksum(b + 3, n - 5);
    EXPECT_EQ(b[n - 2], c >> 8);
    EXPECT_EQ(b[n - 1], c & 0xFF);
    char big[300] = {};
    EXPECT_EQ(encode_str(b, sizeof b, kSay, big, 195), 0u);
}
