// FNV-1a over raw bytes: the fingerprint the simulator's golden tests pin frames and
// trajectories with (any changed bit changes it).
#pragma once
#include <cstddef>
#include <cstdint>

struct Fnv {
    std::uint64_t h = 1469598103934665603ull;
    void add(const void* p, std::size_t n) {
        const auto* b = static_cast<const std::uint8_t*>(p);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
    }
    void d(double v) { add(&v, sizeof v); }
    void i(std::int64_t v) { add(&v, sizeof v); }
};
