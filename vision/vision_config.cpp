// Default colour thresholds; the reasoning for each range is in docs/vision.md.
#include "vision/vision_config.hpp"

namespace vision {

namespace {

ClassThresholds make(std::uint8_t rlo, std::uint8_t rhi, std::uint8_t glo, std::uint8_t ghi,
                     std::uint8_t blo, std::uint8_t bhi, std::uint8_t hlo, std::uint8_t hhi,
                     std::uint8_t ulo, std::uint8_t uhi, std::uint8_t vlo, std::uint8_t vhi) {
    ClassThresholds c;
    const std::uint8_t lo[6] = {rlo, glo, blo, hlo, ulo, vlo};
    const std::uint8_t hi[6] = {rhi, ghi, bhi, hhi, uhi, vhi};
    for (int i = 0; i < 6; ++i) {
        c.lo[i] = lo[i];
        c.hi[i] = hi[i];
    }
    c.enabled = true;
    return c;
}

}  // namespace

Thresholds default_thresholds() {
    Thresholds t;
    //                    R         G         B         H         U         V
    t.cls[kBallIndex] = make(70, 255, 0, 220, 0, 120, 4, 36, 0, 118, 150, 255);  // orange
    t.cls[kGoalIndex] = make(0, 120, 60, 255, 60, 255, 112, 150, 138, 255, 0, 112);  // cyan
    t.cls[kLineIndex] = make(50, 230, 0, 120, 60, 255, 185, 235, 138, 255, 135, 255);  // purple
    return t;
}

}  // namespace vision
