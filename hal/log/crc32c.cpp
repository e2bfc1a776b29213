// CRC-32C (Castagnoli): the SSE4.2 crc32 instruction on x86-64 and the ARMv8 CRC instructions on
// arm64 where the CPU has them (a 57,600-byte frame in a few microseconds), else slicing-by-8
// tables built at compile time. The choice is made once, at the first call.
#include <cstring>

#include "hal/log/format.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#elif defined(__aarch64__)
#include <arm_acle.h>
#include <asm/hwcap.h>
#include <sys/auxv.h>
#endif

namespace hal::log {
namespace {

constexpr std::uint32_t kPoly = 0x82F63B78u;  // Castagnoli, reflected

struct Tables {
    std::uint32_t t[8][256];
    constexpr Tables() : t{} {
        for (std::uint32_t i = 0; i < 256; ++i) {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1u) ? kPoly ^ (c >> 1) : c >> 1;
            t[0][i] = c;
        }
        for (std::uint32_t i = 0; i < 256; ++i)
            for (int s = 1; s < 8; ++s) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFFu];
    }
};
constexpr Tables kT;

// c: the running register (already inverted).
std::uint32_t crc_soft(std::uint32_t c, const unsigned char* p, std::size_t n) {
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
    return c;
}

#if defined(__x86_64__)
__attribute__((target("sse4.2"))) std::uint32_t crc_hw(std::uint32_t c, const unsigned char* p, std::size_t n) {
    std::uint64_t c64 = c;
    while (n >= 8) {
        std::uint64_t v;
        std::memcpy(&v, p, 8);
        c64 = _mm_crc32_u64(c64, v);
        p += 8;
        n -= 8;
    }
    c = static_cast<std::uint32_t>(c64);
    while (n--) c = _mm_crc32_u8(c, *p++);
    return c;
}
bool have_hw() { return __builtin_cpu_supports("sse4.2"); }
#elif defined(__aarch64__)
__attribute__((target("+crc"))) std::uint32_t crc_hw(std::uint32_t c, const unsigned char* p, std::size_t n) {
    while (n >= 8) {
        std::uint64_t v;
        std::memcpy(&v, p, 8);
        c = __crc32cd(c, v);
        p += 8;
        n -= 8;
    }
    while (n--) c = __crc32cb(c, *p++);
    return c;
}
bool have_hw() { return (getauxval(AT_HWCAP) & HWCAP_CRC32) != 0; }
#else
std::uint32_t crc_hw(std::uint32_t c, const unsigned char* p, std::size_t n) { return crc_soft(c, p, n); }
bool have_hw() { return false; }
#endif

using CrcFn = std::uint32_t (*)(std::uint32_t, const unsigned char*, std::size_t);
CrcFn pick() { return have_hw() ? crc_hw : crc_soft; }

}  // namespace

std::uint32_t crc32c(std::uint32_t crc, const void* data, std::size_t n) {
    static const CrcFn fn = pick();
    return ~fn(~crc, static_cast<const unsigned char*>(data), n);
}

std::uint32_t crc32c_portable(std::uint32_t crc, const void* data, std::size_t n) {
    return ~crc_soft(~crc, static_cast<const unsigned char*>(data), n);
}

bool crc32c_hardware() { return have_hw(); }

std::uint32_t record_crc(const RecordHeader& h, const void* a, std::size_t na, const void* b, std::size_t nb) {
    std::uint32_t c = crc32c(0, &h, offsetof(RecordHeader, crc));
    if (na) c = crc32c(c, a, na);
    if (nb) c = crc32c(c, b, nb);
    return c;
}

std::uint32_t record_crc(const RecordHeader& h, const void* payload, std::size_t n) {
    return record_crc(h, payload, n, nullptr, 0);
}

}  // namespace hal::log
