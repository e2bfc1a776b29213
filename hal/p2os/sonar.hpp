// Pioneer 2-DX sonar: the 16 transducers' poses (vendor p2dx parameter file), the firing schedule
// of P2OS (each array fires one disc every 40 ms in its polling sequence, arrays at the same
// time: front 0-7, rear 8-15 by default) and a ray cast of a transducer's cone against line
// segments and circles. Used by the emulator; pure and allocation-free.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/clock.hpp"

namespace hal::p2os {

struct SonarPose {
    double x_mm, y_mm, heading_deg;  // robot frame: x forward, y left, CCW degrees
};
constexpr int kP2dxSonars = 16;
constexpr int kSonarsPerArray = 8;
// Number i (0-15) as the SIP reports it; 0-7 front array (array 1), 8-15 rear (array 2).
extern const SonarPose kP2dxSonarPose[kP2dxSonars];

constexpr double kSonarMaxRangeMm = 5000;     // no echo: the maximum is reported
constexpr double kSonarHalfBeamDeg = 15;      // 30 deg cone (Polaroid 6500 series)
constexpr Micros kSonarCycleUs = 40'000;      // per disc per array (25 Hz), CONFIG SonarCycle

// Obstacles in one plane frame (mm): walls as segments, the ball as a circle.
struct SonarScene {
    struct Seg {
        double x0, y0, x1, y1;
    };
    static constexpr int kMaxSegs = 16;
    Seg segs[kMaxSegs] = {};
    int n_segs = 0;
    double circle_x = 0, circle_y = 0, circle_r = 0;  // r = 0: none
};

// Distance along the ray from (x, y) at angle a (rad) to the nearest obstacle, or max_mm.
double ray_range_mm(const SonarScene& s, double x, double y, double a, double max_mm);
// Range of transducer i for a robot at (x, y, theta): the nearest echo over 7 rays spread across
// the cone (an echo anywhere in the beam returns), clamped to kSonarMaxRangeMm.
double sonar_range_mm(const SonarScene& s, double x_mm, double y_mm, double theta_rad, int i);

// The firing schedule and the readings taken since the last SIP.
class SonarSchedule {
public:
    // Arrays on (bit 0 = array 1 front, bit 1 = array 2 rear); present = arrays fitted.
    void set_present(std::uint8_t arrays) { present_ = arrays; }
    void set_enabled(std::uint8_t arrays);
    std::uint8_t enabled() const { return enabled_ & present_; }
    // A new polling sequence for the arrays whose numbers (1-based as in the POLLING string:
    // 1-8 array 1, 9-16 array 2) appear in seq; an empty sequence turns all sonar off.
    void set_polling(const std::uint8_t* seq, std::size_t n);
    void reset(Micros now_us);
    // Fires every disc due up to now_us; range(i) gives the reading of transducer i.
    template <typename RangeFn>
    void advance(Micros now_us, RangeFn range);
    // Readings since the last take(), oldest first, at most cap; clears them.
    std::size_t take(std::uint8_t* number, std::uint16_t* range_mm, std::size_t cap);
    std::uint64_t fired() const { return fired_; }

private:
    void record(int i, double mm);
    static constexpr int kMaxSeq = 16;
    std::uint8_t seq_[2][kMaxSeq] = {{0, 1, 2, 3, 4, 5, 6, 7}, {8, 9, 10, 11, 12, 13, 14, 15}};
    int seq_len_[2] = {8, 8};
    int pos_[2] = {0, 0};
    std::uint8_t present_ = 3, enabled_ = 0;
    Micros next_us_ = 0;
    static constexpr int kPending = 32;
    std::uint8_t pend_n_[kPending] = {};
    std::uint16_t pend_mm_[kPending] = {};
    int pending_ = 0;
    std::uint64_t fired_ = 0;
};

template <typename RangeFn>
void SonarSchedule::advance(Micros now_us, RangeFn range) {
    if (enabled() == 0) {
        next_us_ = now_us + kSonarCycleUs;
        return;
    }
    int guard = 0;
    while (now_us >= next_us_ && guard++ < 64) {
        for (int a = 0; a < 2; ++a) {
            if (!(enabled() & (1u << a)) || seq_len_[a] == 0) continue;
            const int i = seq_[a][pos_[a] % seq_len_[a]];
            pos_[a] = (pos_[a] + 1) % seq_len_[a];
            record(i, range(i));
        }
        next_us_ += kSonarCycleUs;
    }
    if (next_us_ <= now_us) next_us_ = now_us + kSonarCycleUs;
}

}  // namespace hal::p2os
