// In-process fake V4L2 capture driver behind the grabber's syscall seam: one device node that
// follows the kernel's rules (S_FMT adjusts, EBUSY once buffers exist, EAGAIN when nothing is
// done, POLLERR when not streaming, sequence numbers, monotonic timestamps, ENODEV/POLLHUP after
// an unplug) plus scripted faults. Frames carry a known pattern so conversion can be checked, or
// a given picture (the simulated field's render: a whole trial through the real V4L2 path).
#pragma once
#include <linux/videodev2.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hal/v4l2/sys.hpp"
#include "vision/image.hpp"

namespace fake_v4l2 {

// The scene every frame shows: frame n, source pixel (x, y). Used for BGR24 / RGB24 directly.
vision::Rgb8 pattern_rgb(std::uint32_t n, int x, int y);
// YUYV frames: luma per pixel, chroma per pixel pair (x even), all inside the legal range.
std::uint8_t pattern_y(std::uint32_t n, int x, int y);
std::uint8_t pattern_u(std::uint32_t n, int x_pair, int y);
std::uint8_t pattern_v(std::uint32_t n, int x_pair, int y);

struct DeviceConfig {
    std::string path = "/dev/video0";
    std::uint32_t capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING |
                                 V4L2_CAP_EXT_PIX_FORMAT | V4L2_CAP_DEVICE_CAPS;
    std::uint32_t device_caps =
        V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_EXT_PIX_FORMAT;
    std::string driver = "fakegrab", card = "Fake BT878 grabber", bus_info = "PCI:0000:03:00.0";
    std::vector<std::uint32_t> formats = {V4L2_PIX_FMT_BGR24, V4L2_PIX_FMT_YUYV};
    // Analog-style free scaling within [min, max] (width rounded down to even), or, when
    // non-empty, UVC-style discrete sizes (the nearest by area is chosen).
    int min_w = 48, max_w = 768, min_h = 32, max_h = 480;
    std::vector<std::pair<int, int>> sizes;
    int bpl_pad = 0;              // bytes of padding after each row
    // REQBUFS clamps the count to [min_buffers, max_buffers]; grant >= 0 forces the answer.
    int min_buffers = 2, max_buffers = 16, grant = -1;
    bool timeperframe = true;     // G_PARM/S_PARM supported
    bool fixed_interval = true;   // analog: 1001/30000 whatever is asked
    int inputs = 2;
    bool no_signal = false;
    bool has_std = true;
    bool regular_file = false;    // fstat says S_IFREG (a file standing where the node should be)
};

class FakeDriver final : public hal::v4l2::Sys {
public:
    static constexpr int kPool = 16;
    static constexpr std::size_t kBufBytes = 640 * 480 * 3 + 64 * 480;  // largest frame used

    explicit FakeDriver(DeviceConfig cfg = {});

    // ---- the seam ----
    int open(const char* path, int flags) override;
    int close(int fd) override;
    int fstat(int fd, struct stat* st) override;
    int ioctl(int fd, unsigned long request, void* arg) override;
    void* mmap(void* addr, std::size_t len, int prot, int flags, int fd, off_t off) override;
    int munmap(void* addr, std::size_t len) override;
    int poll(struct pollfd* fds, nfds_t n, int timeout_ms) override;
    hal::Micros monotonic_us() override { return mono_us; }

    // ---- the world ----
    // The driver captures one frame into the oldest queued buffer (stamped mono_us); with none
    // queued, the frame is lost and only the sequence advances. Returns false if lost.
    bool deliver(std::uint32_t extra_flags = 0);
    // The next delivered frame claims only this many bytes (short frame), once.
    void short_next(std::uint32_t bytesused) { short_next_ = bytesused; }
    void lose_frames(std::uint32_t n) { sequence_ += n; }  // lost inside the hardware
    // The next `times` calls of request fail with err (EINTR, EIO, EBUSY, ...).
    void fail_next(unsigned long request, int err, int times = 1);
    void fail_next_poll(int err, int times = 1);
    void unplug();   // the node vanishes; open fds see ENODEV / POLLERR|POLLHUP
    void replug();
    // Another file handle owns the queue (S_FMT / REQBUFS: EBUSY).
    bool other_owner = false;
    // The next poll answers these revents (once), whatever the state.
    short force_revents = 0;
    // Called at every poll before it answers (frames arriving during the wait).
    std::function<void()> on_poll;
    // Timestamps carry TIMESTAMP_MONOTONIC (false: TIMESTAMP_UNKNOWN).
    bool monotonic_stamps = true;
    // When set, frames show this picture (e.g. the simulated field's camera render), scaled to
    // the negotiated size (nearest pixel) and packed in its format, instead of the pattern.
    const vision::CaptureImage* scene = nullptr;

    hal::Micros mono_us = 1'000'000'000;  // the kernel's CLOCK_MONOTONIC

    // ---- what the grabber did ----
    const DeviceConfig& config() const { return cfg_; }
    DeviceConfig& config() { return cfg_; }
    int open_fds() const { return fd_open_ ? 1 : 0; }
    int mapped() const { return mapped_; }
    int queued() const;  // buffers owned by the driver (queued or done)
    int done() const { return static_cast<int>(done_order_.size()); }
    bool plugged() const { return plugged_; }
    bool fd_lost() const { return fd_stale_ || !plugged_; }  // open fd sees ENODEV
    bool streaming() const { return streaming_; }
    bool opened_nonblocking = false;
    int opens = 0, s_fmt_calls = 0, streamons = 0, streamoffs = 0, qbufs = 0, dqbufs = 0;
    int last_poll_timeout_ms = -100, max_poll_timeout_ms = -100;
    std::uint32_t last_sfmt_w = 0, last_sfmt_h = 0, last_sfmt_fourcc = 0;
    v4l2_std_id std_set = 0;
    int input_set = -1;
    std::uint32_t sequence() const { return sequence_; }
    int buffers_allocated() const { return n_bufs_; }
    // The format in effect (after S_FMT).
    const v4l2_pix_format& format() const { return fmt_; }

private:
    enum class BufState : std::uint8_t { user, queued, done };
    struct Buf {
        BufState state = BufState::user;
        v4l2_buffer info{};
        bool mapped = false;
    };
    struct Fault {
        unsigned long request;
        int err;
        int times;
    };
    int check_fd(int fd) const;
    bool take_fault(unsigned long request, int& err);
    void adjust(v4l2_pix_format& p) const;
    void fill(std::uint8_t* dst, std::uint32_t n) const;
    void fill_scene_row(std::uint8_t* row, int y) const;
    int do_ioctl(unsigned long request, void* arg);

    DeviceConfig cfg_;
    std::vector<std::uint8_t> pool_;  // kPool buffers of kBufBytes, allocated once
    Buf bufs_[kPool];
    int n_bufs_ = 0;
    std::vector<int> queue_order_, done_order_;  // buffer indices, oldest first
    v4l2_pix_format fmt_{};
    v4l2_fract interval_{1001, 30000};
    int input_ = 0;
    bool plugged_ = true;
    bool fd_open_ = false;
    bool fd_stale_ = false;  // opened before an unplug
    int fd_num_ = 40;
    bool streaming_ = false;
    std::uint32_t sequence_ = 0;
    std::uint32_t short_next_ = 0;
    int mapped_ = 0;
    std::vector<Fault> faults_;
    int poll_fault_err_ = 0, poll_fault_times_ = 0;
};

}  // namespace fake_v4l2
