// Pacing recorded frames onto the firmware's clock (see replay_source.hpp).
#include "hal/replay/replay_source.hpp"

namespace hal::replay {

ReplaySource::ReplaySource(std::unique_ptr<FrameReader> reader, Micros period_us)
    : reader_(std::move(reader)), period_us_(period_us > 0 ? period_us : 58824), hold_us_(period_us_) {}

bool ReplaySource::read_next() {
    have_next_ = reader_->next(next_);
    if (!have_next_ && reader_->error()[0]) ++counters_.read_errors;
    return have_next_;
}

Micros ReplaySource::key(const ReplayFrame& f) const {
    return key_cycle_ ? f.t_cycle_us : f.index * period_us_;
}

CaptureStatus ReplaySource::capture(CameraFrame& out, Micros now_us) {
    if (finished_) return CaptureStatus::device_lost;
    if (!started_) {
        started_ = true;
        if (!read_next()) {
            finished_ = true;
            if (end_flag_) *end_flag_ = 1;
            return CaptureStatus::device_lost;
        }
        // The first frame says which of the recording's clocks paces the replay.
        key_cycle_ = next_.t_cycle_us >= 0;
        offset_us_ = now_us - key(next_);
        // Capture times keep their distance to the cycle that used them; without cycle times
        // the first frame is taken as fresh.
        capture_offset_us_ = key_cycle_ || next_.t_capture_us < 0 ? offset_us_ : now_us - next_.t_capture_us;
    }
    // Newest frame due by now: recording time + offset <= now.
    bool advanced = false;
    while (have_next_ && key(next_) + offset_us_ <= now_us) {
        if (advanced) ++counters_.skipped;
        if (have_cur_ && key(next_) > key(cur_)) hold_us_ = key(next_) - key(cur_);
        cur_ = next_;  // 57.6 KB copy, no allocation
        have_cur_ = advanced = true;
        read_next();
    }
    if (!have_cur_) return CaptureStatus::timeout;
    if (!have_next_ && now_us - (key(cur_) + offset_us_) >= hold_us_) {
        // The last frame has had its time and nothing follows: the recording is over.
        finished_ = true;
        if (end_flag_) *end_flag_ = 1;
        return CaptureStatus::device_lost;
    }
    if (cur_.index == last_index_)
        ++counters_.repeated;
    else
        ++sequence_;
    last_index_ = cur_.index;
    out.image = cur_.image;
    out.sequence = sequence_;
    const Micros t = cur_.t_capture_us >= 0 ? cur_.t_capture_us : key(cur_);
    out.t_capture_us = cur_.t_capture_us >= 0 ? t + capture_offset_us_ : t + offset_us_;
    ++counters_.delivered;
    return CaptureStatus::ok;
}

}  // namespace hal::replay
