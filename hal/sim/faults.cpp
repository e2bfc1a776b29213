// Fault wrappers: decide per call whether the fault applies, then pass through or misbehave.
#include "hal/sim/faults.hpp"

namespace hal::sim {

FaultyFrameSource::FaultyFrameSource(FrameSource& inner, const FrameFaultConfig& cfg, Clock* clock)
    : inner_(inner), cfg_(cfg), clock_(clock), rng_(cfg.seed) {}

CaptureStatus FaultyFrameSource::capture(CameraFrame& out, Micros now_us) {
    ++stats_.calls;
    // Both draws happen every call, so one fault's setting does not shift the other's sequence.
    const bool drop_r = rng_.uniform() < cfg_.drop_probability;
    const bool corrupt_r = rng_.uniform() < cfg_.corrupt_probability;
    if (cfg_.stall.contains(now_us)) {
        ++stats_.stalled;
        if (clock_ && cfg_.stall.duration_us >= 0) clock_->sleep_until_us(cfg_.stall.start_us + cfg_.stall.duration_us);
        return CaptureStatus::timeout;
    }
    if (drop_r || (cfg_.drop_every_n > 0 && stats_.calls % static_cast<std::uint32_t>(cfg_.drop_every_n) == 0)) {
        ++stats_.dropped;
        return CaptureStatus::dropped;
    }
    const CaptureStatus s = inner_.capture(out, now_us);
    if (s != CaptureStatus::ok) return s;
    if (corrupt_r || (cfg_.corrupt_every_n > 0 && stats_.calls % static_cast<std::uint32_t>(cfg_.corrupt_every_n) == 0)) {
        ++stats_.corrupted;
        // A torn frame: a band of rows shifted sideways and sprinkled with garbage.
        vision::CaptureImage& im = out.image;
        const int h = im.height, w = im.width;
        if (h > 0 && w > 0) {
            const int y0 = static_cast<int>(rng_.uniform() * h);
            const int band = 8 + static_cast<int>(rng_.uniform() * 24);
            const int shift = 5 + static_cast<int>(rng_.uniform() * (w / 2));
            for (int y = y0; y < y0 + band && y < h; ++y) {
                vision::Rgb8* row = im.row(y);
                vision::Rgb8 tmp[vision::kCaptureWidth];
                for (int x = 0; x < w; ++x) tmp[x] = row[(x + shift) % w];
                for (int x = 0; x < w; ++x) {
                    row[x] = tmp[x];
                    if ((rng_.next() & 7) == 0) {
                        const std::uint64_t g = rng_.next();
                        row[x] = vision::Rgb8{static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(g >> 8),
                                              static_cast<std::uint8_t>(g >> 16)};
                    }
                }
            }
        }
        if (!cfg_.corrupt_silently) return CaptureStatus::corrupt;
    }
    return CaptureStatus::ok;
}

FaultyRobotBase::FaultyRobotBase(RobotBase& inner, const BaseFaultConfig& cfg) : inner_(inner), cfg_(cfg) {}

BaseStatus FaultyRobotBase::command(const BaseCommand& cmd, Micros now_us) {
    if (cfg_.link_down.contains(now_us)) {
        ++stats_.lost_commands;
        return BaseStatus::link_down;
    }
    return inner_.command(cmd, now_us);
}

BaseStatus FaultyRobotBase::poll(BaseState& out, Micros now_us) {
    if (cfg_.link_down.contains(now_us)) {
        ++stats_.lost_polls;
        out.link_ok = false;
        return BaseStatus::link_down;
    }
    if (cfg_.stale_reports.contains(now_us) && have_last_) {
        ++stats_.stale_polls;
        out = last_;
        return BaseStatus::ok;
    }
    const BaseStatus s = inner_.poll(out, now_us);
    if (s == BaseStatus::ok) {
        last_ = out;
        have_last_ = true;
    }
    return s;
}

void FaultyRobotBase::stop(Micros now_us) {
    if (cfg_.link_down.contains(now_us)) {
        ++stats_.lost_stops;
        return;
    }
    inner_.stop(now_us);
}

}  // namespace hal::sim
