// CRC-32 (IEEE, zlib's), slicing-by-8: eight 256-entry tables built once at compile time, so a
// 57,600-byte frame costs tens of microseconds, not hundreds.
#include <cstring>

#include "hal/log/format.hpp"

namespace hal::log {
namespace {

struct Tables {
    std::uint32_t t[8][256];
    constexpr Tables() : t{} {
        for (std::uint32_t i = 0; i < 256; ++i) {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[0][i] = c;
        }
        for (std::uint32_t i = 0; i < 256; ++i)
            for (int s = 1; s < 8; ++s) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFFu];
    }
};
constexpr Tables kT;

}  // namespace

std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::uint32_t c = ~crc;
    while (n >= 8) {
        std::uint32_t lo, hi;
        std::memcpy(&lo, p, 4);  // little-endian hosts (format.hpp)
        std::memcpy(&hi, p + 4, 4);
        lo ^= c;
        c = kT.t[7][lo & 0xFFu] ^ kT.t[6][(lo >> 8) & 0xFFu] ^ kT.t[5][(lo >> 16) & 0xFFu] ^ kT.t[4][lo >> 24] ^
            kT.t[3][hi & 0xFFu] ^ kT.t[2][(hi >> 8) & 0xFFu] ^ kT.t[1][(hi >> 16) & 0xFFu] ^ kT.t[0][hi >> 24];
        p += 8;
        n -= 8;
    }
    while (n--) c = kT.t[0][(c ^ *p++) & 0xFFu] ^ (c >> 8);
    return ~c;
}

std::uint32_t record_crc(const RecordHeader& h, const void* a, std::size_t na, const void* b, std::size_t nb) {
    std::uint32_t c = crc32(0, &h, offsetof(RecordHeader, crc));
    if (na) c = crc32(c, a, na);
    if (nb) c = crc32(c, b, nb);
    return c;
}

std::uint32_t record_crc(const RecordHeader& h, const void* payload, std::size_t n) {
    return record_crc(h, payload, n, nullptr, 0);
}

}  // namespace hal::log
