// The recorder-log frame reader (see log_reader.hpp).
#include "hal/replay/log_reader.hpp"

#include <cstdio>
#include <cstring>

#if __has_include("hal/log/reader.hpp")
#include "hal/log/reader.hpp"

namespace hal::replay {

namespace {

class LogReader final : public FrameReader {
public:
    bool open(const std::string& path, std::string& error) {
        path_ = path;
        if (!r_.open(path.c_str())) {
            error = r_.error();
            return false;
        }
        const hal::log::ReadStatus s = r_.next();
        hal::log::FileHeader fh{};
        if (s != hal::log::ReadStatus::ok || !hal::log::parse_file_header(r_, fh, nullptr, nullptr)) {
            char buf[320];
            error = s == hal::log::ReadStatus::ok ? path + ": byte 0: the first record is not a file header"
                                                  : std::string(r_.describe(s, buf, sizeof buf));
            return false;
        }
        frame_every_ = fh.frame_every;
        if (frame_every_ == 0) {
            error = path + ": recorded without frames ([recorder] frame_every=0): nothing to replay";
            return false;
        }
        err_.reserve(320);
        return true;
    }
    bool next(ReplayFrame& out) override {
        for (;;) {
            const hal::log::ReadStatus s = r_.next();
            if (s == hal::log::ReadStatus::end || s == hal::log::ReadStatus::torn) return false;
            if (s == hal::log::ReadStatus::io_error || s == hal::log::ReadStatus::bad_version) {
                char buf[320];
                err_ = r_.describe(s, buf, sizeof buf);
                return false;
            }
            if (s != hal::log::ReadStatus::ok) {  // damage: on to the next good record
                ++damaged_;
                if (!r_.resync()) return false;
                continue;
            }
            if (r_.type() == hal::log::RecordType::cycle) {
                hal::log::CycleRecord c;
                if (r_.get(c)) {
                    last_cycle_ = static_cast<std::int64_t>(c.cycle);
                    last_deadline_us_ = c.deadline_us;
                }
                continue;
            }
            if (r_.type() != hal::log::RecordType::frame) continue;
            hal::log::FrameRecord fr;
            const std::uint8_t* rgb = nullptr;
            if (!hal::log::parse_frame(r_, fr, &rgb) || fr.width != vision::kCaptureWidth ||
                fr.height != vision::kCaptureHeight) {
                ++damaged_;
                continue;
            }
            out.image.set_size(fr.width, fr.height);
            for (int y = 0; y < fr.height; ++y)
                std::memcpy(out.image.row(y), rgb + static_cast<std::size_t>(y) * fr.width * 3, static_cast<std::size_t>(fr.width) * 3);
            out.index = n_++;
            out.cycle = static_cast<std::int64_t>(fr.cycle);
            out.t_capture_us = fr.capture_us;
            // Its cycle's scheduled start; a frame whose cycle record was lost gets its capture
            // time's place (the cycle record comes first in a log).
            out.t_cycle_us = last_cycle_ == out.cycle ? last_deadline_us_ : fr.capture_us;
            return true;
        }
    }
    const char* error() const override { return err_.c_str(); }
    std::string describe() const override {
        return "recorder log " + path_ + " (a frame every " + std::to_string(frame_every_) + " cycles" +
               (damaged_ ? ", " + std::to_string(damaged_) + " damaged records skipped" : std::string()) + ")";
    }

private:
    hal::log::Reader r_;
    std::string path_, err_;
    std::uint32_t frame_every_ = 0;
    std::int64_t last_cycle_ = -1, n_ = 0;
    hal::Micros last_deadline_us_ = 0;
    std::uint64_t damaged_ = 0;
};

}  // namespace

std::unique_ptr<FrameReader> open_log(const std::string& path, std::string& error) {
    error.clear();
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return nullptr;
    std::uint32_t magic = 0;
    const bool is_log = std::fread(&magic, sizeof magic, 1, f) == 1 && magic == hal::log::kRecordMagic;
    std::fclose(f);
    if (!is_log) return nullptr;
    auto r = std::make_unique<LogReader>();
    if (!r->open(path, error)) return nullptr;
    return r;
}

}  // namespace hal::replay

#else  // no hal/log in this tree: no recorder logs

namespace hal::replay {
std::unique_ptr<FrameReader> open_log(const std::string&, std::string& error) {
    error.clear();
    return nullptr;
}
}  // namespace hal::replay

#endif
