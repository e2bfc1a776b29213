// Percentile ranges per channel; the hue range is the shortest circular window.
#include "vision/calibration.hpp"

#include "vision/classifiers.hpp"
#include "vision/huv.hpp"

namespace vision {

bool ThresholdCalibrator::add(View<const Rgb8> rgb, View<const std::uint8_t> labels, int* bad_x,
                              int* bad_y) {
    if (rgb.width != labels.width || rgb.height != labels.height) return false;
    for (int y = 0; y < rgb.height; ++y)
        for (int x = 0; x < rgb.width; ++x) {
            const std::uint8_t l = labels.at(x, y);
            if (l == kLabelIgnore) continue;
            if (l > kMaxClasses) {
                if (bad_x) *bad_x = x;
                if (bad_y) *bad_y = y;
                return false;
            }
            const Rgb8 p = rgb.at(x, y);
            samples_.push_back(Sample{p, l});
            if (l == 0) continue;
            const Huv8 q = rgb_to_huv(p);
            const std::uint8_t ch[6] = {p.r, p.g, p.b, q.h, q.u, q.v};
            for (int c = 0; c < 6; ++c) hist_[l - 1][c][ch[c]]++;
            count_[l - 1]++;
        }
    return true;
}

namespace {

// Smallest [lo, hi] (linear) holding at least keep of n samples, cutting equal tails.
void linear_range(const std::int64_t* h, std::int64_t n, double tail, std::uint8_t& lo, std::uint8_t& hi) {
    const std::int64_t cut = static_cast<std::int64_t>(tail * static_cast<double>(n));
    std::int64_t acc = 0;
    int a = 0;
    while (a < 255 && acc + h[a] <= cut) acc += h[a++];
    acc = 0;
    int b = 255;
    while (b > a && acc + h[b] <= cut) acc += h[b--];
    lo = static_cast<std::uint8_t>(a);
    hi = static_cast<std::uint8_t>(b);
}

// Shortest circular window holding at least (1 - 2 tail) n samples; lo > hi when it wraps.
void circular_range(const std::int64_t* h, std::int64_t n, double tail, std::uint8_t& lo, std::uint8_t& hi) {
    const std::int64_t need = n - 2 * static_cast<std::int64_t>(tail * static_cast<double>(n));
    int best_len = 256, best_lo = 0;
    for (int s = 0; s < 256; ++s) {
        if (h[s] == 0) continue;  // a shortest window starts on an occupied level
        std::int64_t acc = 0;
        for (int len = 1; len <= 256; ++len) {
            acc += h[(s + len - 1) & 255];
            if (acc >= need) {
                if (len < best_len) {
                    best_len = len;
                    best_lo = s;
                }
                break;
            }
        }
    }
    lo = static_cast<std::uint8_t>(best_lo);
    hi = static_cast<std::uint8_t>((best_lo + best_len - 1) & 255);
}

}  // namespace

Thresholds ThresholdCalibrator::derive(double tail, int margin) const {
    if (tail < 0) tail = 0;
    if (tail > 0.25) tail = 0.25;
    Thresholds t;
    for (int k = 0; k < kMaxClasses; ++k) {
        if (count_[k] == 0) continue;
        ClassThresholds& c = t.cls[k];
        c.enabled = true;
        for (int ch = 0; ch < 6; ++ch) {
            if (ch == 3) {
                circular_range(hist_[k][ch], count_[k], tail, c.lo[ch], c.hi[ch]);
                const int len = (c.hi[ch] - c.lo[ch] + 256) % 256 + 1;
                if (len + 2 * margin >= 256) {
                    c.lo[ch] = 0;
                    c.hi[ch] = 255;
                } else {
                    c.lo[ch] = static_cast<std::uint8_t>((c.lo[ch] - margin + 256) & 255);
                    c.hi[ch] = static_cast<std::uint8_t>((c.hi[ch] + margin) & 255);
                }
            } else {
                linear_range(hist_[k][ch], count_[k], tail, c.lo[ch], c.hi[ch]);
                const int lo = c.lo[ch] - margin, hi = c.hi[ch] + margin;
                c.lo[ch] = static_cast<std::uint8_t>(lo < 0 ? 0 : lo);
                c.hi[ch] = static_cast<std::uint8_t>(hi > 255 ? 255 : hi);
            }
        }
    }
    return t;
}

ThresholdCalibrator::Score ThresholdCalibrator::score(const Thresholds& t, int cls) const {
    BruceClassifier b;
    b.configure(t);
    Score s;
    std::int64_t hit = 0;
    for (const Sample& p : samples_) {
        const bool in = (b.classify_pixel(p.rgb, rgb_to_huv(p.rgb)) >> cls) & 1;
        const bool lab = p.label == cls + 1;
        s.labelled += lab;
        s.claimed += in;
        hit += in && lab;
    }
    s.recall = s.labelled ? static_cast<double>(hit) / s.labelled : 0;
    s.precision = s.claimed ? static_cast<double>(hit) / s.claimed : 0;
    return s;
}

}  // namespace vision
