// Pixel classification: one interface, three methods (linear thresholds, Bruce LUT-AND, ALife).
#pragma once
#include <cstdint>

#include "vision/image.hpp"

namespace vision {

// HUV: hue plus BT.601 chroma U, V; see docs/vision.md for the exact integer formula.
struct Huv8 {
    std::uint8_t h, u, v;
};

// One bit per colour class in a per-pixel mask; room for 8 classes.
enum ClassBit : std::uint8_t { kBall = 1u << 0, kGoal = 1u << 1, kLine = 1u << 2 };
constexpr int kNumClasses = 3;
constexpr int kMaxClasses = 8;

// Inclusive [lo, hi] per channel, channels in the order R, G, B, H, U, V.
struct ClassThresholds {
    std::uint8_t lo[6] = {0, 0, 0, 0, 0, 0};
    std::uint8_t hi[6] = {255, 255, 255, 255, 255, 255};
    bool enabled = false;
};

struct Thresholds {
    ClassThresholds cls[kMaxClasses];
};

class PixelClassifier {
public:
    virtual ~PixelClassifier() = default;
    virtual const char* name() const = 0;
    // Sets the thresholds; called at start-up (and by calibration), never in the cycle.
    virtual void configure(const Thresholds& t) = 0;
    // out(x, y) = bitmask of the classes pixel (x, y) belongs to. Sizes of rgb, huv, out agree.
    virtual void classify(View<const Rgb8> rgb, View<const Huv8> huv, View<std::uint8_t> out) = 0;
};

}  // namespace vision
