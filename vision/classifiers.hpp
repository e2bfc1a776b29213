// The two table-free/table-driven colour classifiers: linear min/max thresholds and Bruce's
// (CMVision) per-channel bit tables. Same Thresholds in -> identical class maps out.
#pragma once
#include <cstdint>

#include "vision/classifier.hpp"
#include "vision/simd.hpp"

namespace vision {

// Channel order of ClassThresholds::lo/hi.
enum Channel : int { kR = 0, kG, kB, kH, kU, kV, kNumChannels };

// A level v lies in [lo, hi] (inclusive). lo > hi means the wrapped range [lo, 255] U [0, hi],
// which is how a hue range across red (e.g. 240..10) is written.
inline bool in_range(std::uint8_t v, std::uint8_t lo, std::uint8_t hi) {
    return lo <= hi ? (v >= lo && v <= hi) : (v >= lo || v <= hi);
}

// Method 1: for every enabled class, 12 comparisons per pixel (the thesis's slowest method).
class LinearClassifier final : public PixelClassifier {
public:
    const char* name() const override { return "linear"; }
    void configure(const Thresholds& t) override;
    void classify(View<const Rgb8> rgb, View<const Huv8> huv, View<std::uint8_t> out) override;

private:
    Thresholds t_{};
    int active_[kMaxClasses] = {};
    int num_active_ = 0;
};

// Method 2: six 256-entry tables, bit k set where the level is in class k's range; membership is
// R[r] & G[g] & B[b] (two ANDs) & H[h] & U[u] & V[v] (two ANDs), then AND of both spaces.
class BruceClassifier final : public PixelClassifier {
public:
    const char* name() const override { return "bruce"; }
    void configure(const Thresholds& t) override;
    void classify(View<const Rgb8> rgb, View<const Huv8> huv, View<std::uint8_t> out) override;

    // The table lookups alone, for columns from_x.. (classify() does the lookup with AVX-512
    // VBMI byte permutes or arm64 NEON TBL when chosen and present; tests compare them).
    void classify_portable(View<const Rgb8> rgb, View<const Huv8> huv, View<std::uint8_t> out,
                           int from_x = 0) const;
    // The vector path classify() tries (best_isa() unless set; portable: the tables alone), and
    // the one the last classify() really ran (portable where this CPU lacks the chosen one).
    void set_isa(Isa isa) { isa_ = isa; }
    Isa isa() const { return isa_; }
    Isa last_isa() const { return last_; }

    std::uint8_t classify_pixel(Rgb8 p, Huv8 q) const {
        const std::uint8_t rgb = static_cast<std::uint8_t>(lut_[kR][p.r] & lut_[kG][p.g] & lut_[kB][p.b]);
        const std::uint8_t huv = static_cast<std::uint8_t>(lut_[kH][q.h] & lut_[kU][q.u] & lut_[kV][q.v]);
        return static_cast<std::uint8_t>(rgb & huv);
    }

private:
    alignas(64) std::uint8_t lut_[kNumChannels][256] = {};
    Isa isa_ = best_isa();
    Isa last_ = Isa::portable;
};

}  // namespace vision
