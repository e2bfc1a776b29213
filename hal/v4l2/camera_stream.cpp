// V4L2 grabber, streaming: each cycle's poll / DQBUF / convert / QBUF, the reopen with backoff
// after a loss, and the bounded, counted recoveries after EIO, POLLERR or a failed QBUF.
#include "hal/v4l2/camera.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hal::v4l2 {

CaptureStatus V4l2Camera::lose_device(const char* what, int err, Micros now_us) {
    fail(what, err);
    ++counters_.device_lost;
    teardown();
    backoff_us_ = settings_.reopen_first_us;
    next_open_us_ = now_us + backoff_us_;
    return CaptureStatus::device_lost;
}

CaptureStatus V4l2Camera::recover_stream(Micros now_us) {
    if (++eio_streak_ >= settings_.eio_reopen_after) {
        char m[200];
        std::snprintf(m, sizeof m, "%d stream errors in a row, reopening (last: %.140s)",
                      eio_streak_, err_);
        return lose_device(m, 0, now_us);
    }
    ++counters_.stream_restarts;
    std::uint32_t t = kCapture;
    if (xioctl(VIDIOC_STREAMOFF, &t) < 0) return lose_device("VIDIOC_STREAMOFF", errno, now_us);
    streaming_ = false;
    // STREAMOFF returned every buffer to us and restarts the driver's sequence numbering.
    have_seq_ = false;
    seq_base_ = next_out_seq_;
    if (!start_stream()) return lose_device("restarting the stream", errno, now_us);
    return CaptureStatus::corrupt;
}

// Closed: a reopen when one is due (backoff doubling to reopen_max_us). false with the status
// to return when the device is still not there.
bool V4l2Camera::reopen_if_closed(Micros now_us, CaptureStatus& st) {
    if (fd_ >= 0) return true;
    st = CaptureStatus::device_lost;
    if (!wanted_ || now_us < next_open_us_) {
        ++counters_.lost_calls;
        return false;
    }
    if (!try_open(now_us)) {
        ++counters_.open_failures;
        ++counters_.lost_calls;
        backoff_us_ = backoff_us_ == 0 ? settings_.reopen_first_us : 2 * backoff_us_;
        if (backoff_us_ > settings_.reopen_max_us) backoff_us_ = settings_.reopen_max_us;
        next_open_us_ = now_us + backoff_us_;
        return false;
    }
    return true;
}

// poll() for a finished buffer within poll_timeout_ms, retried on EINTR: poll's result.
int V4l2Camera::wait_for_frame(pollfd& pfd) {
    int r = -1;
    for (int i = 0; i <= kEintrRetries; ++i) {
        // After a signal, only look again: the wait budget was spent.
        r = sys_.poll(&pfd, 1, i == 0 ? settings_.poll_timeout_ms : 0);
        if (r >= 0 || errno != EINTR) break;
        ++counters_.eintr_retries;
    }
    return r;
}

// Takes every finished buffer, keeps the newest good one (held, its buffer hb), gives the older
// ones straight back. false with the status to return after a DQBUF / QBUF failure.
bool V4l2Camera::dequeue_newest(Micros now_us, int& held, v4l2_buffer& hb, bool& saw_bad, CaptureStatus& st) {
    for (int i = 0; i <= n_buffers_; ++i) {
        v4l2_buffer b{};
        b.type = kCapture;
        b.memory = V4L2_MEMORY_MMAP;
        if (xioctl(VIDIOC_DQBUF, &b) < 0) {
            const int e = errno;
            if (e == EAGAIN) break;
            // A held buffer needs no requeue: STREAMOFF (restart) or close reclaims it.
            if (e == ENODEV) return st = lose_device("VIDIOC_DQBUF", e, now_us), false;
            if (e == EIO) ++counters_.eio;
            fail("VIDIOC_DQBUF", e);
            return st = recover_stream(now_us), false;
        }
        if (have_seq_) {
            const std::uint32_t gap = b.sequence - last_seq_ - 1u;
            if (gap < 0x80000000u) counters_.frames_dropped += gap;
        }
        have_seq_ = true;
        last_seq_ = b.sequence;
        int give_back = -1;
        if (b.index >= static_cast<std::uint32_t>(n_buffers_)) {
            saw_bad = true;  // never queued by us: a driver bug; nothing to requeue
        } else if (b.flags & V4L2_BUF_FLAG_ERROR) {
            ++counters_.error_flag;
            saw_bad = true;
            give_back = static_cast<int>(b.index);
        } else if (b.bytesused < min_frame_bytes(layout_)) {
            ++counters_.short_frames;
            saw_bad = true;
            give_back = static_cast<int>(b.index);
        } else {
            if (held >= 0) {
                ++counters_.frames_stale;
                give_back = held;
            }
            held = static_cast<int>(b.index);
            hb = b;
        }
        if (give_back >= 0 && !queue(give_back)) {
            const int e = errno;
            if (e == ENODEV) return st = lose_device("VIDIOC_QBUF", e, now_us), false;
            if (e == EIO) ++counters_.eio;
            fail("VIDIOC_QBUF", e);
            return st = recover_stream(now_us), false;
        }
    }
    return true;
}

// The held buffer converted into out with its capture time and sequence, then requeued.
void V4l2Camera::deliver(int held, const v4l2_buffer& hb, CameraFrame& out, Micros now_us) {
    convert_frame(static_cast<const std::uint8_t*>(buffers_[held].addr), layout_, out.image);
    if ((hb.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
        const Micros ts_us = static_cast<Micros>(hb.timestamp.tv_sec) * 1000000 +
                             static_cast<Micros>(hb.timestamp.tv_usec);
        Micros age_us = sys_.monotonic_us() - ts_us;
        if (age_us < 0) age_us = 0;
        out.t_capture_us = now_us - age_us + settings_.timestamp_offset_us;
    } else {
        ++counters_.ts_not_monotonic;
        out.t_capture_us = now_us + settings_.timestamp_offset_us;
    }
    out.sequence = seq_base_ + hb.sequence;
    next_out_seq_ = out.sequence + 1;
    ++counters_.frames_ok;
    eio_streak_ = 0;
    if (!queue(held)) {
        // The frame itself is good; the queue is repaired now and the next call sees the result.
        const int e = errno;
        if (e == ENODEV) {
            lose_device("VIDIOC_QBUF", e, now_us);
        } else {
            if (e == EIO) ++counters_.eio;
            fail("VIDIOC_QBUF", e);
            recover_stream(now_us);
        }
    }
}

CaptureStatus V4l2Camera::capture(CameraFrame& out, Micros now_us) {
    CaptureStatus st = CaptureStatus::ok;
    if (!reopen_if_closed(now_us, st)) return st;

    pollfd pfd{fd_, POLLIN, 0};
    const int r = wait_for_frame(pfd);
    if (r < 0) return lose_device("poll", errno, now_us);
    if (r == 0) {
        ++counters_.timeouts;
        return CaptureStatus::timeout;
    }
    if (pfd.revents & (POLLHUP | POLLNVAL))
        return lose_device("poll: POLLHUP (unplugged?)", 0, now_us);

    int held = -1;
    v4l2_buffer hb{};
    bool saw_bad = false;
    if (!dequeue_newest(now_us, held, hb, saw_bad, st)) return st;
    if (held < 0) {
        if (saw_bad) return CaptureStatus::corrupt;
        if (pfd.revents & POLLERR) {
            // POLLERR with the device still there: nothing queued or the stream stopped.
            ++counters_.poll_errors;
            fail("poll: POLLERR", 0);
            return recover_stream(now_us);
        }
        ++counters_.timeouts;
        return CaptureStatus::timeout;
    }
    deliver(held, hb, out, now_us);
    return CaptureStatus::ok;
}

}  // namespace hal::v4l2
