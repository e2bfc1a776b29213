// [camera] source=replay:PATH: recorded frames as the firmware's camera, at the loop rate. A
// recording that knows the cycle time of each frame (a recorder log; a video's frame times) is
// paced by it: each capture() delivers the newest frame whose cycle came at or before the same
// time since the start. One without (a directory of files) plays one frame a cycle. The
// original capture time moves onto the firmware's clock, so the percept's ages are as recorded.
// The same frame again (same sequence) when none newer is due; after the last one, device_lost
// and finished().
#pragma once
#include <csignal>
#include <cstdint>
#include <memory>

#include "hal/frame_source.hpp"
#include "hal/replay/frame_reader.hpp"

namespace hal::replay {

struct ReplayCounters {
    std::uint64_t delivered = 0;   // capture() calls answered ok
    std::uint64_t repeated = 0;    // ... with the frame of the previous call (none newer due)
    std::uint64_t skipped = 0;     // frames never delivered (a newer one was due)
    std::uint64_t read_errors = 0;
};

class ReplaySource final : public FrameSource {
public:
    // period_us: the loop period, the spacing of frames whose recording has no times.
    ReplaySource(std::unique_ptr<FrameReader> reader, Micros period_us);
    CaptureStatus capture(CameraFrame& out, Micros now_us) override;
    bool finished() const { return finished_; }
    // Set to 1 when the last frame has been played (the firmware's stop flag: it ends the run).
    void set_end_flag(volatile std::sig_atomic_t* flag) { end_flag_ = flag; }
    const ReplayCounters& counters() const { return counters_; }
    const FrameReader& reader() const { return *reader_; }
    // The recording's own record of the frame delivered last (index, cycle, original times).
    const ReplayFrame& current() const { return cur_; }

private:
    bool read_next();            // into next_, have_next_
    Micros key(const ReplayFrame& f) const;  // the recording's time of f, for pacing

    std::unique_ptr<FrameReader> reader_;
    Micros period_us_;
    ReplayFrame cur_, next_;
    bool started_ = false, have_cur_ = false, have_next_ = false, finished_ = false;
    bool key_cycle_ = false;     // paced by the recording's cycle times (else one a cycle)
    Micros offset_us_ = 0;       // firmware time = recording's pacing time + offset
    Micros capture_offset_us_ = 0;  // ... and for its capture times
    Micros hold_us_ = 0;         // the recording's frame spacing: how long the last one stays
    std::uint32_t sequence_ = 0;
    std::int64_t last_index_ = -1;
    volatile std::sig_atomic_t* end_flag_ = nullptr;
    ReplayCounters counters_;
};

}  // namespace hal::replay
