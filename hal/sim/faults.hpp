// Fault wrappers over any FrameSource / RobotBase: camera stalls, dropped and corrupt frames,
// a dropped base link and stale base reports, on a schedule or at seeded random.
#pragma once
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/frame_source.hpp"
#include "hal/robot_base.hpp"
#include "hal/sim/rng.hpp"

namespace hal::sim {

// A time window [start_us, start_us + duration_us); duration < 0 = until forever;
// start < 0 = never.
struct FaultWindow {
    Micros start_us = -1;
    Micros duration_us = 0;
    bool contains(Micros t) const {
        return start_us >= 0 && t >= start_us && (duration_us < 0 || t < start_us + duration_us);
    }
};

struct FrameFaultConfig {
    FaultWindow stall;              // capture blocks until the window ends, then times out
    int drop_every_n = 0;           // every n-th capture call is dropped (0 = off)
    double drop_probability = 0;    // each capture dropped with this probability
    int corrupt_every_n = 0;        // every n-th capture call is corrupt (0 = off)
    double corrupt_probability = 0;
    bool corrupt_silently = false;  // true: damaged pixels with status ok; false: status corrupt
    std::uint64_t seed = 1;
};

struct FrameFaultStats {
    std::uint32_t calls = 0, stalled = 0, dropped = 0, corrupted = 0;
};

class FaultyFrameSource final : public FrameSource {
public:
    // clock (optional): a stall sleeps on it, so a simulated clock jumps like a blocked read.
    FaultyFrameSource(FrameSource& inner, const FrameFaultConfig& cfg, Clock* clock = nullptr);
    CaptureStatus capture(CameraFrame& out, Micros now_us) override;
    const FrameFaultStats& stats() const { return stats_; }

private:
    FrameSource& inner_;
    FrameFaultConfig cfg_;
    Clock* clock_;
    Rng rng_;
    FrameFaultStats stats_;
};

struct BaseFaultConfig {
    FaultWindow link_down;    // nothing gets through either way (stop included: the robot's
                              // own watchdog is what stops it)
    FaultWindow stale_reports; // link up, but poll keeps returning the last report from before
};

struct BaseFaultStats {
    std::uint32_t lost_commands = 0, lost_polls = 0, lost_stops = 0, stale_polls = 0;
};

class FaultyRobotBase final : public RobotBase {
public:
    FaultyRobotBase(RobotBase& inner, const BaseFaultConfig& cfg);
    BaseStatus command(const BaseCommand& cmd, Micros now_us) override;
    BaseStatus poll(BaseState& out, Micros now_us) override;
    void stop(Micros now_us) override;
    const BaseFaultStats& stats() const { return stats_; }

private:
    RobotBase& inner_;
    BaseFaultConfig cfg_;
    BaseState last_{};
    bool have_last_ = false;
    BaseFaultStats stats_;
};

}  // namespace hal::sim
