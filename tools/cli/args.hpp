// Numeric command-line arguments of the tools, checked whole: "12x", "", " 5", "1e99" or a value
// outside the option's range is refused with a message naming the tool, the option and the text
// (the caller then exits 2), never read as 0 or clamped as atoi/strtol would.
#pragma once
#include <cstdint>
#include <limits>
#include <type_traits>

namespace cli {

// A decimal integer (optional leading '-') in [lo, hi]. On failure prints
// `TOOL: OPT "TEXT": not an integer in [LO, HI]` to stderr and returns false; out is untouched.
bool int_arg(const char* tool, const char* opt, const char* text, long long lo, long long hi, long long& out);

// A finite decimal number in [lo, hi]; the same message with "not a number in".
bool real_arg(const char* tool, const char* opt, const char* text, double lo, double hi, double& out);

// The same for any integer type: the range is also clipped to what T holds.
template <class T>
bool int_arg(const char* tool, const char* opt, const char* text, long long lo, long long hi, T& out) {
    static_assert(std::is_integral_v<T> && sizeof(T) <= sizeof(long long), "an integer type");
    using L = std::numeric_limits<T>;
    constexpr long long kMax = static_cast<unsigned long long>(L::max()) >
                                       static_cast<unsigned long long>(std::numeric_limits<long long>::max())
                                   ? std::numeric_limits<long long>::max()
                                   : static_cast<long long>(L::max());
    constexpr long long kMin = std::is_signed_v<T> ? static_cast<long long>(L::min()) : 0;
    if (lo < kMin) lo = kMin;
    if (hi > kMax) hi = kMax;
    long long v = 0;
    if (!int_arg(tool, opt, text, lo, hi, v)) return false;
    out = static_cast<T>(v);
    return true;
}

}  // namespace cli
