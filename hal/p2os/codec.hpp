// P2OS / ARCOS packet codec: framing, checksum and argument encoding shared by the driver
// (client side) and the robot emulator (robot side). Pure functions on caller buffers.
#pragma once
#include <cstddef>
#include <cstdint>

namespace hal::p2os {

constexpr std::uint8_t kHeader0 = 0xFA;
constexpr std::uint8_t kHeader1 = 0xFB;
// count = bytes after the count byte, checksum included. P2OS ignores count > 200; a packet
// needs at least a command/type byte plus the two checksum bytes.
constexpr std::size_t kMinCount = 3;
constexpr std::size_t kMaxCount = 200;
constexpr std::size_t kMaxPacket = kMaxCount + 3;

// Argument type bytes.
constexpr std::uint8_t kArgInt = 0x3B;     // positive int, 2 bytes little-endian
constexpr std::uint8_t kArgNegInt = 0x1B;  // negative int, 2 bytes hold the absolute value
constexpr std::uint8_t kArgStr = 0x2B;     // string: length byte, chars (ARIA adds a NUL)

// Client command numbers (the fact sheet's table; only what this project uses or emulates).
enum Cmd : std::uint8_t {
    kPulse = 0, kSync0 = 0,
    kOpen = 1, kSync1 = 1,
    kClose = 2, kSync2 = 2,
    kPolling = 3, kEnable = 4, kSetA = 5, kSetV = 6, kSetO = 7, kMove = 8, kRotate = 9,
    kSetRV = 10, kVel = 11, kHead = 12, kDHead = 13, kSay = 15, kConfig = 18, kEncoder = 19,
    kRVel = 21, kDcHead = 22, kSetRA = 23, kSonar = 28, kStop = 29, kDigOut = 30, kVel2 = 32,
    kGripper = 33, kIoRequest = 40, kBumpStall = 44, kHostBaud = 50, kEStop = 55,
    kBatteryInfo = 62,
};

// Robot packet types.
constexpr std::uint8_t kSipStopped = 0x32;
constexpr std::uint8_t kSipMoving = 0x33;
constexpr std::uint8_t kConfigPacket = 0x20;
constexpr std::uint8_t kEncoderPacket = 0x90;
constexpr std::uint8_t kIoPacket = 0xF0;

// Checksum over body[0..n) = everything between the count byte and the checksum: 16-bit sum of
// big-endian byte pairs, an odd last byte XORed in.
std::uint16_t checksum(const std::uint8_t* body, std::size_t n);

// Frames body[0..n) (command or type byte first) into out. Returns the packet length, or 0 when
// it does not fit in cap or the body is empty / longer than kMaxCount - 2.
std::size_t frame(std::uint8_t* out, std::size_t cap, const std::uint8_t* body, std::size_t n);

// Client commands. Each returns the packet length or 0 (argument out of range, no room).
std::size_t encode_cmd(std::uint8_t* out, std::size_t cap, std::uint8_t cmd);
// |value| <= 65535 (two bytes of magnitude); sign goes into the type byte.
std::size_t encode_int(std::uint8_t* out, std::size_t cap, std::uint8_t cmd, std::int32_t value);
std::size_t encode_str(std::uint8_t* out, std::size_t cap, std::uint8_t cmd, const char* s,
                       std::size_t len);
// VEL2: left/right wheel speeds in Vel2Divisor units, each in [-128, 127]. The two bytes form
// one 16-bit two's-complement word (high = left, low = right) sent in sign-magnitude form, so
// the robot's "apply the sign, split the bytes" decode gives back both wheels exactly.
std::size_t encode_vel2(std::uint8_t* out, std::size_t cap, std::int32_t left_units,
                        std::int32_t right_units);

// Robot side: an int argument starting at arg (type byte first), n bytes available.
enum class ArgStatus : std::uint8_t { ok, missing, bad_type };
ArgStatus decode_int_arg(const std::uint8_t* arg, std::size_t n, std::int32_t& value);
// VEL2 decode of a signed int argument.
void decode_vel2(std::int32_t value, std::int32_t& left_units, std::int32_t& right_units);

inline std::uint16_t get_u16(const std::uint8_t* p) {
    return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::int16_t get_i16(const std::uint8_t* p) {
    return static_cast<std::int16_t>(get_u16(p));
}
inline void put_u16(std::uint8_t* p, std::uint16_t v) {
    p[0] = static_cast<std::uint8_t>(v & 0xFF);
    p[1] = static_cast<std::uint8_t>(v >> 8);
}

}  // namespace hal::p2os
