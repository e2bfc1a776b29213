// P2OS packet framing and argument encoding (see codec.hpp and the fact sheet).
#include "hal/p2os/codec.hpp"

#include <cstring>

namespace hal::p2os {

std::uint16_t checksum(const std::uint8_t* body, std::size_t n) {
    std::uint32_t c = 0;
    std::size_t i = 0;
    while (n > 1) {
        c = (c + (static_cast<std::uint32_t>(body[i]) << 8 | body[i + 1])) & 0xFFFF;
        i += 2;
        n -= 2;
    }
    if (n > 0) c ^= body[i];
    return static_cast<std::uint16_t>(c);
}

std::size_t frame(std::uint8_t* out, std::size_t cap, const std::uint8_t* body, std::size_t n) {
    if (n == 0 || n + 2 > kMaxCount || n + 5 > cap) return 0;
    out[0] = kHeader0;
    out[1] = kHeader1;
    out[2] = static_cast<std::uint8_t>(n + 2);
    std::memmove(out + 3, body, n);
    const std::uint16_t c = checksum(out + 3, n);
    out[3 + n] = static_cast<std::uint8_t>(c >> 8);
    out[4 + n] = static_cast<std::uint8_t>(c & 0xFF);
    return n + 5;
}

std::size_t encode_cmd(std::uint8_t* out, std::size_t cap, std::uint8_t cmd) {
    return frame(out, cap, &cmd, 1);
}

std::size_t encode_int(std::uint8_t* out, std::size_t cap, std::uint8_t cmd, std::int32_t value) {
    if (value > 65535 || value < -65535) return 0;
    const std::uint32_t mag = static_cast<std::uint32_t>(value < 0 ? -value : value);
    const std::uint8_t body[4] = {cmd, value < 0 ? kArgNegInt : kArgInt,
                                  static_cast<std::uint8_t>(mag & 0xFF),
                                  static_cast<std::uint8_t>(mag >> 8)};
    return frame(out, cap, body, sizeof body);
}

std::size_t encode_str(std::uint8_t* out, std::size_t cap, std::uint8_t cmd, const char* s,
                       std::size_t len) {
    // cmd, 0x2B, len, chars, NUL must fit in kMaxCount - 2 body bytes.
    if (len + 4 > kMaxCount - 2) return 0;
    std::uint8_t body[kMaxCount];
    body[0] = cmd;
    body[1] = kArgStr;
    body[2] = static_cast<std::uint8_t>(len);
    std::memcpy(body + 3, s, len);
    body[3 + len] = 0;
    return frame(out, cap, body, len + 4);
}

std::size_t encode_vel2(std::uint8_t* out, std::size_t cap, std::int32_t left_units,
                        std::int32_t right_units) {
    if (left_units < -128 || left_units > 127 || right_units < -128 || right_units > 127) return 0;
    const auto word = static_cast<std::uint16_t>((static_cast<std::uint8_t>(left_units) << 8) |
                                                 static_cast<std::uint8_t>(right_units));
    return encode_int(out, cap, kVel2, static_cast<std::int16_t>(word));
}

ArgStatus decode_int_arg(const std::uint8_t* arg, std::size_t n, std::int32_t& value) {
    if (n < 3) return ArgStatus::missing;
    const std::int32_t mag = get_u16(arg + 1);
    if (arg[0] == kArgInt) {
        value = mag;
    } else if (arg[0] == kArgNegInt) {
        value = -mag;
    } else {
        return ArgStatus::bad_type;
    }
    return ArgStatus::ok;
}

void decode_vel2(std::int32_t value, std::int32_t& left_units, std::int32_t& right_units) {
    const auto word = static_cast<std::uint16_t>(value & 0xFFFF);
    right_units = static_cast<std::int8_t>(word & 0xFF);
    left_units = static_cast<std::int8_t>(word >> 8);
}

}  // namespace hal::p2os
