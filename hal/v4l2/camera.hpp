// The firmware's real camera: a V4L2 memory-mapped streaming grabber (bttv-style analog cards and
// UVC webcams) that delivers the newest frame as 160x120 RGB with its kernel capture time, never
// waits longer than a few milliseconds, and recovers from driver errors and unplugging by itself.
#pragma once
#include <linux/videodev2.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "hal/clock.hpp"
#include "hal/frame_source.hpp"
#include "hal/v4l2/convert.hpp"
#include "hal/v4l2/sys.hpp"

namespace hal::v4l2 {

enum class TvStandard : std::uint8_t { none, ntsc, pal };  // none: leave the driver's standard

// Everything the grabber is told; read once at construction (check_settings() says what is legal).
struct V4l2Settings {
    // A stable name (/dev/v4l/by-id/... or by-path/...) survives re-enumeration after an unplug;
    // reopening always uses this path.
    std::string device = "/dev/video0";
    // The size asked of the driver. Whatever the driver answers must be an integer multiple of
    // 160x120 per axis (it is box-filtered down); anything else is refused at open.
    int width = 160;
    int height = 120;
    // Pixel formats in order of preference; 0 ends the list. BGR24 first: bttv's "24 bpp RGB",
    // no conversion. YUYV: UVC webcams and most grabbers. RGB24 last.
    std::uint32_t formats[3] = {V4L2_PIX_FMT_BGR24, V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_RGB24};
    int input = -1;                        // VIDIOC_S_INPUT index; -1 leaves it
    TvStandard standard = TvStandard::none;
    // Wanted frame interval in seconds (num/den, e.g. 1/30); 0/0 leaves the driver's. Analog
    // grabbers are tied to the TV standard and answer 1001/30000 (NTSC) whatever is asked.
    std::uint32_t interval_num = 0;
    std::uint32_t interval_den = 0;
    int poll_timeout_ms = 3;               // longest wait in capture(); 0..10
    int buffer_count = 4;                  // REQBUFS request; 2..kMaxBuffers
    int eio_reopen_after = 3;              // consecutive EIO restarts before close + reopen
    Micros reopen_first_us = 100'000;      // backoff after a loss: first wait, doubling
    Micros reopen_max_us = 2'000'000;      // ... up to this
    // Added to the buffer's timestamp. Drivers stamp the end of the frame (bttv, UVC); a negative
    // offset of about half a frame time moves it to mid-exposure.
    Micros timestamp_offset_us = 0;
    // If set, QUERYCAP's bus_info must equal it (guards against another camera on the path).
    std::string bus_info;
};

// Empty string: settings are valid; else what is wrong (static text or settings field name).
const char* check_settings(const V4l2Settings& s);

// One counter per kind of event, cumulative since construction.
struct V4l2Counters {
    std::uint64_t frames_ok = 0;         // frames delivered
    std::uint64_t timeouts = 0;          // poll timed out or DQBUF said EAGAIN
    std::uint64_t frames_stale = 0;      // ready frames skipped for a newer one (requeued unseen)
    std::uint64_t frames_dropped = 0;    // sequence gaps: frames the driver lost
    std::uint64_t error_flag = 0;        // buffers with V4L2_BUF_FLAG_ERROR (dropped, requeued)
    std::uint64_t short_frames = 0;      // bytesused below a full frame (dropped, requeued)
    std::uint64_t eintr_retries = 0;     // ioctl/poll interrupted and retried
    std::uint64_t eio = 0;               // DQBUF / QBUF EIO
    std::uint64_t poll_errors = 0;       // POLLERR without a device loss
    std::uint64_t stream_restarts = 0;   // STREAMOFF / requeue / STREAMON recoveries
    std::uint64_t device_lost = 0;       // ENODEV, POLLHUP, repeated EIO: closed for reopen
    std::uint64_t opens = 0;             // successful opens (the first and every reopen)
    std::uint64_t open_failures = 0;
    std::uint64_t lost_calls = 0;        // capture() calls answered device_lost while closed
    std::uint64_t ts_not_monotonic = 0;  // buffers without TIMESTAMP_MONOTONIC (now_us used)
    std::uint64_t no_signal = 0;         // opens where ENUMINPUT reported V4L2_IN_ST_NO_SIGNAL
};

// What the driver agreed to at the last open (read back, not what was asked).
struct V4l2Negotiated {
    std::uint32_t pixelformat = 0;
    int width = 0, height = 0, bytesperline = 0;
    std::uint32_t sizeimage = 0, field = 0;
    std::uint32_t interval_num = 0, interval_den = 0;  // 0/0: driver has no TIMEPERFRAME
    int buffers = 0;                                   // granted by REQBUFS (mapped: <= kMax)
    std::uint32_t device_caps = 0;
    char driver[16] = {}, card[32] = {}, bus_info[32] = {};
};

class V4l2Camera final : public FrameSource {
public:
    static constexpr int kMaxBuffers = 8;

    // Throws std::invalid_argument (init time only) when check_settings() rejects s. Does not
    // touch the device; call open(). sys: the syscall seam (tests pass a fake driver).
    explicit V4l2Camera(const V4l2Settings& s, Sys& sys = libc_sys());
    ~V4l2Camera() override;
    V4l2Camera(const V4l2Camera&) = delete;
    V4l2Camera& operator=(const V4l2Camera&) = delete;

    // Opens, negotiates, maps and starts streaming. false: last_error() says why, the device is
    // closed and capture() keeps retrying with backoff (a camera plugged in later is picked up).
    bool open(Micros now_us);
    void close();
    bool is_open() const { return fd_ >= 0; }

    // Newest frame: waits at most poll_timeout_ms. timeout = no new frame; corrupt = the driver
    // flagged or truncated the frame, or the stream was restarted after an error; device_lost =
    // closed, reopening with backoff. Allocates nothing.
    CaptureStatus capture(CameraFrame& out, Micros now_us) override;

    const V4l2Counters& counters() const { return counters_; }
    const V4l2Negotiated& negotiated() const { return neg_; }
    const V4l2Settings& settings() const { return settings_; }
    // The last failure, naming the device and the call ("/dev/video0: VIDIOC_S_FMT: Device or
    // resource busy ..."); empty when none yet.
    const char* last_error() const { return err_; }
    // The last open failed because this device cannot do what the settings ask (not V4L2, no
    // streaming, no decodable format, a size that is no multiple of 160x120, < 2 buffers, bad
    // input/standard, other bus_info): retrying will not help, the firmware should stop with
    // last_error(). false for transient failures (absent, busy, unplugged).
    bool incompatible() const { return incompatible_; }
    // Writes the counters as one line of "name=value" pairs into buf; returns buf.
    const char* format_counters(char* buf, std::size_t len) const;

private:
    static constexpr int kEintrRetries = 8;  // a signal storm must not turn into an unbounded loop
    static constexpr std::uint32_t kCapture = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    struct Buffer {
        void* addr = nullptr;
        std::size_t length = 0;
    };

    bool try_open(Micros now_us);
    // try_open()'s steps (camera_open.cpp).
    bool check_device();
    bool select_input();
    bool negotiate_format();
    bool choose_format(std::uint32_t& chosen);
    bool set_interval();
    bool setup_buffers();
    void teardown();
    bool start_stream();
    int xioctl(unsigned long request, void* arg);
    bool queue(int index);
    // Recovery after EIO, POLLERR or a failed QBUF: restart, or close for reopen if repeated.
    CaptureStatus recover_stream(Micros now_us);
    CaptureStatus lose_device(const char* what, int err, Micros now_us);
    // capture()'s steps (camera_stream.cpp).
    bool reopen_if_closed(Micros now_us, CaptureStatus& st);
    int wait_for_frame(pollfd& pfd);
    bool dequeue_newest(Micros now_us, int& held, v4l2_buffer& hb, bool& saw_bad, CaptureStatus& st);
    void deliver(int held, const v4l2_buffer& hb, CameraFrame& out, Micros now_us);
    void fail(const char* what, int err);
    void refuse(const char* what);  // fail() and mark incompatible

    V4l2Settings settings_;
    Sys& sys_;
    int fd_ = -1;
    bool wanted_ = false;          // open() was called: keep reopening after losses
    Micros next_open_us_ = 0;
    Micros backoff_us_ = 0;
    int eio_streak_ = 0;
    Buffer buffers_[kMaxBuffers];
    int n_buffers_ = 0;            // mapped
    bool buffers_allocated_ = false;
    bool streaming_ = false;
    FrameLayout layout_;
    V4l2Negotiated neg_;
    bool have_seq_ = false;
    std::uint32_t last_seq_ = 0;   // driver sequence of the last dequeued buffer
    std::uint32_t seq_base_ = 0;   // keeps CameraFrame::sequence increasing across restarts
    std::uint32_t next_out_seq_ = 0;
    V4l2Counters counters_;
    char err_[256] = {};
    bool incompatible_ = false;
};

}  // namespace hal::v4l2
