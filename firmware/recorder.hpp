// The firmware's flight recorder: the telemetry stage turns the blackboard into one CycleRecord
// a cycle (and a FrameRecord every [recorder] frame_every cycles), appends them to the recorder's
// fixed ring and drains it within the stage's budget. Format: hal/log/format.hpp; use and
// figures: docs/recorder.md. Built once in init(); nothing allocates while cycles run.
#pragma once
#include <cstdint>
#include <string>

#include "firmware/config.hpp"
#include "firmware/cycle.hpp"
#include "firmware/executive.hpp"
#include "hal/log/format.hpp"
#include "hal/log/recorder.hpp"
#include "vision/image.hpp"

namespace fw {

class FlightRecorder {
public:
    // Opens the first log file (cfg.recorder.enabled must be set); false with a message.
    // table / count: the cycle table, copied into the file header with the budgets.
    bool init(const Config& cfg, const ExecutiveCore& ex, const Stage<Blackboard>* table, std::size_t count,
              hal::Clock& schedule, hal::Clock& meter, std::string& error);
    bool active() const { return rec_.active(); }
    hal::Micros meter_now() const { return meter_->now_us(); }

    // The telemetry stage's part: this cycle's records into the ring, then the drain, which
    // stops once budget_us have passed since t0_us on the meter clock.
    void on_cycle(const Blackboard& bb, hal::Micros t0_us, hal::Micros budget_us);
    // The simulated field's ground truth for the cycle that just ran (experiments --record).
    void record_truth(const hal::log::TruthRecord& t);
    // Drains what is left, writes the end record, closes the file (also on a re-init).
    void close();

    const hal::log::RecorderCounts& counts() const { return rec_.counts(); }
    const hal::log::Recorder& engine() const { return rec_; }
    const char* path() const { return sink_.path(); }  // the file being written
    const char* error() const { return rec_.error(); }
    // The configuration text the file header carries (for tests).
    const std::string& config_text() const { return config_text_; }

private:
    void fill_cycle(const Blackboard& bb);
    hal::log::Recorder rec_;
    hal::log::DirSink sink_;
    hal::Clock* meter_ = nullptr;
    const ExecutiveCore* ex_ = nullptr;
    std::int64_t frame_every_ = 0;
    std::uint64_t last_safe_states_ = 0, last_misses_ = 0;
    std::string config_text_;
    hal::log::CycleRecord cyc_{};
    std::uint8_t rgb_[vision::kCaptureWidth * vision::kCaptureHeight * 3];
};

}  // namespace fw
