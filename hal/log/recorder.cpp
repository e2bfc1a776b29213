// The recorder's ring, drain and rotation, and the directory sink (non-blocking writes where the
// kernel has them for files: pwritev2 with RWF_NOWAIT; plain writev() where it says it has not).
#include "hal/log/recorder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hal::log {

// ---- DirSink -------------------------------------------------------------------------------------
bool DirSink::init(const char* dir, const char* prefix, char* error, std::size_t n) {
    close_file();
    path_[0] = '\0';
    if (std::snprintf(dir_, sizeof dir_, "%s", dir) >= static_cast<int>(sizeof dir_)) {
        std::snprintf(error, n, "recorder: directory name too long: %s", dir);
        return false;
    }
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        std::snprintf(error, n, "recorder: cannot create directory %s: %s", dir, std::strerror(errno));
        return false;
    }
    struct stat st{};
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        std::snprintf(error, n, "recorder: %s is not a directory", dir);
        return false;
    }
    for (int k = 1; k < 1000; ++k) {
        if (k == 1)
            std::snprintf(prefix_, sizeof prefix_, "%s", prefix);
        else
            std::snprintf(prefix_, sizeof prefix_, "%s_%d", prefix, k);
        char first[sizeof path_];
        make_path(0, first, sizeof first);
        if (access(first, F_OK) != 0) return true;
    }
    std::snprintf(error, n, "recorder: no free file name for %s in %s", prefix, dir);
    return false;
}

void DirSink::make_path(std::uint32_t index, char* out, std::size_t n) const {
    std::snprintf(out, n, "%s/%s-%03u.log", dir_, prefix_, index);
}

bool DirSink::open_file(std::uint32_t index, char* error, std::size_t n) {
    close_file();
    make_path(index, path_, sizeof path_);
    fd_ = ::open(path_, O_WRONLY | O_CREAT | O_EXCL | O_NONBLOCK | O_CLOEXEC, 0644);
    if (fd_ < 0) {
        std::snprintf(error, n, "recorder: cannot create %s: %s", path_, std::strerror(errno));
        return false;
    }
    return true;
}

long DirSink::write(const iovec* v, int cnt, bool nowait) {
    if (fd_ < 0) {
        errno = EBADF;
        return -1;
    }
    while (true) {
        ssize_t r;
        if (nowait && nowait_) {
            r = pwritev2(fd_, v, cnt, -1, RWF_NOWAIT);
            if (r < 0 && (errno == EOPNOTSUPP || errno == EINVAL)) {
                nowait_ = false;  // this kernel / file system cannot: plain writes from now on
                continue;
            }
        } else {
            r = ::writev(fd_, v, cnt);
        }
        if (r < 0 && errno == EINTR) continue;
        return static_cast<long>(r);
    }
}

void DirSink::close_file() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

// ---- Recorder ------------------------------------------------------------------------------------
namespace {
constexpr std::size_t kEndSize = sizeof(RecordHeader) + sizeof(EndRecord);
constexpr int kForceAfterBlockedDrains = 16;  // about a second at 17 Hz of nothing but EAGAIN

RecordHeader make_header(RecordType t, std::size_t length) {
    RecordHeader h{};
    h.magic = kRecordMagic;
    h.version = kFormatVersion;
    h.type = static_cast<std::uint16_t>(t);
    h.length = static_cast<std::uint32_t>(length);
    return h;
}
}  // namespace

bool Recorder::init(const RecorderSettings& s, const FileHeader& header, const char* config, std::size_t config_n,
                    Sink& sink, Clock& meter, char* error, std::size_t n) {
    active_ = false;
    set_ = s;
    sink_ = &sink;
    meter_ = &meter;
    counts_ = RecorderCounts{};
    error_[0] = '\0';
    head_ = tail_ = 0;
    mark_head_ = mark_n_ = 0;
    file_index_ = 0;
    blocked_drains_ = 0;
    idle_drains_ = 0;
    cycle_ = 0;
    stage_ = nullptr;
    stage_len_ = stage_off_ = 0;
    rotate_after_stage_ = false;
    if (s.ring_bytes < 4096 || s.ring_bytes > kRingCapacity) {
        std::snprintf(error, n, "recorder: ring of %zu bytes: must be 4096 to %zu", s.ring_bytes, kRingCapacity);
        return false;
    }
    if (s.drain_bytes == 0 || s.flush_every < 1) {
        std::snprintf(error, n, "recorder: drain_bytes and flush_every must be positive");
        return false;
    }
    ring_size_ = s.ring_bytes;
    header_len_ = sizeof(RecordHeader) + sizeof(FileHeader) + config_n;
    if (header_len_ > kStageCapacity) {
        std::snprintf(error, n, "recorder: configuration text of %zu bytes does not fit the file header (%zu)",
                      config_n, kStageCapacity - sizeof(RecordHeader) - sizeof(FileHeader));
        return false;
    }
    if (s.file_bytes < header_len_ + kEndSize + 4096) {
        std::snprintf(error, n, "recorder: file_bytes %llu is too small for the file header (%zu bytes)",
                      static_cast<unsigned long long>(s.file_bytes), header_len_);
        return false;
    }
    FileHeader fh = header;
    std::memcpy(fh.magic, kFileMagic, sizeof kFileMagic);
    fh.format_version = kFormatVersion;
    fh.config_length = static_cast<std::uint32_t>(config_n);
    const RecordHeader rh = make_header(RecordType::file_header, sizeof(FileHeader) + config_n);
    std::memcpy(header_rec_, &rh, sizeof rh);
    std::memcpy(header_rec_ + sizeof rh, &fh, sizeof fh);
    if (config_n) std::memcpy(header_rec_ + sizeof rh + sizeof fh, config, config_n);
    if (!sink.open_file(0, error, n)) return false;
    counts_.files = 1;
    stage_header(0);
    file_planned_ = header_len_;
    file_records_ = 0;
    active_ = true;
    return true;
}

void Recorder::stage_header(std::uint64_t first_cycle) {
    FileHeader* fh = reinterpret_cast<FileHeader*>(header_rec_ + sizeof(RecordHeader));
    fh->file_index = file_index_;
    fh->first_cycle = first_cycle;
    RecordHeader* rh = reinterpret_cast<RecordHeader*>(header_rec_);
    rh->crc = record_crc(*rh, header_rec_ + sizeof(RecordHeader), header_len_ - sizeof(RecordHeader));
    stage_ = header_rec_;
    stage_len_ = header_len_;
    stage_off_ = 0;
    rotate_after_stage_ = false;
}

void Recorder::stage_end(std::uint32_t reason, std::uint64_t records, std::uint64_t cycles) {
    EndRecord e{};
    e.cycles = cycles;
    e.records = records;
    e.dropped_records = counts_.dropped_records;
    e.dropped_bytes = counts_.dropped_bytes;
    e.write_errors = counts_.write_errors;
    e.reason = reason;
    RecordHeader h = make_header(RecordType::end, sizeof e);
    h.crc = record_crc(h, &e, sizeof e);
    std::memcpy(end_rec_, &h, sizeof h);
    std::memcpy(end_rec_ + sizeof h, &e, sizeof e);
    stage_ = end_rec_;
    stage_len_ = sizeof end_rec_;
    stage_off_ = 0;
}

bool Recorder::fits(std::size_t n, std::size_t also) const {
    return active_ && used() + sizeof(RecordHeader) + n + also <= ring_size_;
}

void Recorder::copy_in(const void* p, std::size_t n) {
    const auto* src = static_cast<const std::uint8_t*>(p);
    std::size_t at = static_cast<std::size_t>(tail_ % ring_size_);
    const std::size_t first = std::min(n, ring_size_ - at);
    std::memcpy(ring_ + at, src, first);
    if (n > first) std::memcpy(ring_, src + first, n - first);
    tail_ += n;
}

bool Recorder::append(RecordType type, const void* a, std::size_t na, const void* b, std::size_t nb) {
    const std::size_t payload = na + nb;
    const std::size_t rec = sizeof(RecordHeader) + payload;
    if (!active_ || payload > kMaxPayload || !fits(payload)) {
        ++counts_.dropped_records;
        counts_.dropped_bytes += rec;
        return false;
    }
    if (file_records_ > 0 && file_planned_ + rec + kEndSize > set_.file_bytes) {
        if (mark_n_ == kMaxMarks) {  // rotations waiting beyond the capacity: wait for the disk
            ++counts_.dropped_records;
            counts_.dropped_bytes += rec;
            return false;
        }
        marks_[(mark_head_ + mark_n_++) % kMaxMarks] = Mark{tail_, file_records_, cycle_};
        file_planned_ = header_len_;
        file_records_ = 0;
    }
    RecordHeader h = make_header(type, payload);
    h.crc = record_crc(h, a, na, b, nb);
    copy_in(&h, sizeof h);
    if (na) copy_in(a, na);
    if (nb) copy_in(b, nb);
    file_planned_ += rec;
    ++file_records_;
    ++counts_.records;
    counts_.ring_high_water = std::max(counts_.ring_high_water, used());
    return true;
}

void Recorder::fail(const char* what, int err) {
    ++counts_.write_errors;
    std::snprintf(error_, sizeof error_, "recorder: %s: %s (recording stopped)", what, std::strerror(err));
    active_ = false;
}

long Recorder::write_some(std::size_t limit, bool nowait) {
    iovec v[2];
    int cnt = 0;
    if (stage_) {
        v[0] = {const_cast<std::uint8_t*>(stage_ + stage_off_), std::min(limit, stage_len_ - stage_off_)};
        cnt = 1;
    } else {
        std::uint64_t end = tail_;
        if (mark_n_ > 0) end = std::min(end, marks_[mark_head_].at);
        const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(end - head_, limit));
        const std::size_t at = static_cast<std::size_t>(head_ % ring_size_);
        const std::size_t first = std::min(n, ring_size_ - at);
        v[0] = {ring_ + at, first};
        cnt = 1;
        if (n > first) v[cnt++] = {ring_, n - first};
    }
    const long r = sink_->write(v, cnt, nowait);
    if (r < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
        fail("write", errno);
        return -1;
    }
    if (r == 0) return 0;
    ++counts_.writes;
    counts_.bytes_written += static_cast<std::uint64_t>(r);
    if (stage_) {
        stage_off_ += static_cast<std::size_t>(r);
    } else {
        head_ += static_cast<std::uint64_t>(r);
    }
    return r;
}

void Recorder::drain(Micros budget_us) {
    if (!active_) return;
    if (++idle_drains_ < set_.flush_every && used() < set_.flush_bytes && mark_n_ == 0) return;
    idle_drains_ = 0;
    const Micros t0 = meter_->now_us();
    std::size_t written = 0;
    bool first = true;
    const bool force = blocked_drains_ >= kForceAfterBlockedDrains;
    bool blocked = false;
    while (active_ && written < set_.drain_bytes) {
        if (stage_ && stage_off_ == stage_len_) {  // staged bytes are out
            stage_ = nullptr;
            if (rotate_after_stage_) {
                sink_->close_file();
                ++file_index_;
                if (!sink_->open_file(file_index_, error_, sizeof error_)) {
                    ++counts_.write_errors;
                    active_ = false;
                    return;
                }
                ++counts_.files;
                stage_header(marks_[mark_head_].next_cycle);
                mark_head_ = (mark_head_ + 1) % kMaxMarks;
                --mark_n_;
            }
            continue;
        }
        if (!stage_ && mark_n_ > 0 && head_ == marks_[mark_head_].at) {  // this file is full
            stage_end(kEndRotated, marks_[mark_head_].records, marks_[mark_head_].next_cycle);
            rotate_after_stage_ = true;
            continue;
        }
        if (!stage_ && head_ == tail_) break;  // all out
        if (!first && meter_->now_us() - t0 >= budget_us) {
            ++counts_.budget_stops;
            break;
        }
        first = false;
        const long r = write_some(set_.drain_bytes - written, !force);
        if (r < 0) return;
        if (r == 0) {
            ++counts_.would_block;
            blocked = true;
            break;
        }
        written += static_cast<std::size_t>(r);
    }
    if (force && !blocked) ++counts_.forced_writes;
    blocked_drains_ = blocked ? blocked_drains_ + 1 : 0;
}

void Recorder::close(std::uint64_t cycles, Micros timeout_us) {
    if (!active_) {
        if (sink_) sink_->close_file();
        return;
    }
    const Micros t0 = meter_->now_us();
    int stalls = 0;  // drains in a row that wrote nothing (a sink that takes nothing at all)
    while (active_ && pending() && meter_->now_us() - t0 < timeout_us && stalls < 1000) {
        blocked_drains_ = kForceAfterBlockedDrains;  // shutting down: waiting is allowed now
        idle_drains_ = set_.flush_every;
        const std::uint64_t before = counts_.bytes_written;
        drain(timeout_us);
        stalls = counts_.bytes_written == before ? stalls + 1 : 0;
    }
    if (active_ && !pending()) {
        stage_end(kEndClosed, file_records_, cycles);
        while (active_ && stage_off_ < stage_len_ && meter_->now_us() - t0 < timeout_us)
            if (write_some(stage_len_ - stage_off_, false) < 0) break;
        stage_ = nullptr;
    }
    sink_->close_file();
    active_ = false;
}

}  // namespace hal::log
