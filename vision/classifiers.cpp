// Linear-threshold and Bruce LUT-AND classifiers.
#include "vision/classifiers.hpp"

#include "vision/simd_neon.hpp"
#include "vision/simd_x86.hpp"

namespace vision {

void LinearClassifier::configure(const Thresholds& t) {
    t_ = t;
    num_active_ = 0;
    for (int k = 0; k < kMaxClasses; ++k)
        if (t.cls[k].enabled) active_[num_active_++] = k;
}

void LinearClassifier::classify(View<const Rgb8> rgb, View<const Huv8> huv,
                                View<std::uint8_t> out) {
    for (int y = 0; y < out.height; ++y) {
        const Rgb8* p = rgb.row(y);
        const Huv8* q = huv.row(y);
        std::uint8_t* o = out.row(y);
        for (int x = 0; x < out.width; ++x) {
            std::uint8_t m = 0;
            for (int i = 0; i < num_active_; ++i) {
                const int k = active_[i];
                const ClassThresholds& c = t_.cls[k];
                // Chroma first: most background pixels (grey walls, floor) fail it at once.
                if (in_range(q[x].u, c.lo[kU], c.hi[kU]) && in_range(q[x].v, c.lo[kV], c.hi[kV]) &&
                    in_range(q[x].h, c.lo[kH], c.hi[kH]) && in_range(p[x].r, c.lo[kR], c.hi[kR]) &&
                    in_range(p[x].g, c.lo[kG], c.hi[kG]) && in_range(p[x].b, c.lo[kB], c.hi[kB]))
                    m = static_cast<std::uint8_t>(m | (1u << k));
            }
            o[x] = m;
        }
    }
}

void BruceClassifier::configure(const Thresholds& t) {
    for (int ch = 0; ch < kNumChannels; ++ch)
        for (int v = 0; v < 256; ++v) {
            std::uint8_t bits = 0;
            for (int k = 0; k < kMaxClasses; ++k) {
                const ClassThresholds& c = t.cls[k];
                if (c.enabled && in_range(static_cast<std::uint8_t>(v), c.lo[ch], c.hi[ch]))
                    bits = static_cast<std::uint8_t>(bits | (1u << k));
            }
            lut_[ch][v] = bits;
        }
}

void BruceClassifier::classify(View<const Rgb8> rgb, View<const Huv8> huv,
                               View<std::uint8_t> out) {
    int done = 0;
    if (isa_ == Isa::avx512 && isa_available(Isa::avx512)) done = simd::bruce_avx512(lut_, rgb, huv, out);
    else if (isa_ == Isa::neon && simd::have_neon_tbl()) done = simd::bruce_neon(lut_, rgb, huv, out);
    last_ = done > 0 ? isa_ : Isa::portable;
    classify_portable(rgb, huv, out, done);
}

void BruceClassifier::classify_portable(View<const Rgb8> rgb, View<const Huv8> huv,
                                        View<std::uint8_t> out, int from_x) const {
    for (int y = 0; y < out.height; ++y) {
        const Rgb8* p = rgb.row(y);
        const Huv8* q = huv.row(y);
        std::uint8_t* o = out.row(y);
        for (int x = from_x; x < out.width; ++x) o[x] = classify_pixel(p[x], q[x]);
    }
}

}  // namespace vision
