// The fake V4L2 driver of fake_v4l2.hpp: a single capture node modelled on videobuf2's rules.
#include "tests/v4l2/fake_v4l2.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/sysmacros.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace fake_v4l2 {

namespace {
constexpr std::uint32_t kOffsetStep = 0x100000;  // mmap cookie per buffer index

int bpp_of(std::uint32_t fourcc) { return fourcc == V4L2_PIX_FMT_YUYV ? 2 : 3; }

void set_str(std::uint8_t* dst, std::size_t cap, const std::string& s) {
    std::memset(dst, 0, cap);
    std::memcpy(dst, s.data(), std::min(cap - 1, s.size()));
}

int fail(int err) {
    errno = err;
    return -1;
}
}  // namespace

vision::Rgb8 pattern_rgb(std::uint32_t n, int x, int y) {
    return vision::Rgb8{static_cast<std::uint8_t>((x * 3 + n * 5) & 255),
                        static_cast<std::uint8_t>((y * 7 + n * 11) & 255),
                        static_cast<std::uint8_t>((x + 2 * y + n * 13) & 255)};
}
std::uint8_t pattern_y(std::uint32_t n, int x, int y) {
    return static_cast<std::uint8_t>(16 + (x * 5 + y * 3 + static_cast<int>(n) * 7) % 220);
}
std::uint8_t pattern_u(std::uint32_t n, int x_pair, int y) {
    return static_cast<std::uint8_t>(16 + (x_pair * 9 + y * 4 + static_cast<int>(n) * 3) % 225);
}
std::uint8_t pattern_v(std::uint32_t n, int x_pair, int y) {
    return static_cast<std::uint8_t>(16 + (x_pair * 4 + y * 11 + static_cast<int>(n)) % 225);
}

FakeDriver::FakeDriver(DeviceConfig cfg) : cfg_(std::move(cfg)), pool_(kPool * kBufBytes, 0) {
    // Reserved once so that nothing the grabber triggers allocates (its no-allocation test).
    queue_order_.reserve(kPool);
    done_order_.reserve(kPool);
    faults_.reserve(32);
    fmt_.width = 640;
    fmt_.height = 480;
    fmt_.pixelformat = cfg_.formats.empty() ? V4L2_PIX_FMT_BGR24 : cfg_.formats[0];
    adjust(fmt_);
}

int FakeDriver::check_fd(int fd) const {
    if (!fd_open_ || fd != fd_num_) return EBADF;
    if (fd_stale_ || !plugged_) return ENODEV;
    return 0;
}

bool FakeDriver::take_fault(unsigned long request, int& err) {
    for (auto it = faults_.begin(); it != faults_.end(); ++it) {
        if (it->request != request) continue;
        err = it->err;
        if (--it->times <= 0) faults_.erase(it);
        return true;
    }
    return false;
}

void FakeDriver::fail_next(unsigned long request, int err, int times) {
    faults_.push_back(Fault{request, err, times});
}

void FakeDriver::fail_next_poll(int err, int times) {
    poll_fault_err_ = err;
    poll_fault_times_ = times;
}

void FakeDriver::unplug() {
    plugged_ = false;
    if (fd_open_) fd_stale_ = true;
}

void FakeDriver::replug() { plugged_ = true; }

int FakeDriver::queued() const {
    return static_cast<int>(queue_order_.size() + done_order_.size());
}

int FakeDriver::open(const char* path, int flags) {
    if (path == nullptr) return fail(EFAULT);
    if (!plugged_ || cfg_.path != path) return fail(ENOENT);
    if ((flags & O_ACCMODE) != O_RDWR) return fail(EINVAL);  // the fake wants what the grabber must do
    if (fd_open_) return fail(EMFILE);                       // one handle is all the fake models
    opened_nonblocking = (flags & O_NONBLOCK) != 0;
    fd_open_ = true;
    fd_stale_ = false;
    ++fd_num_;
    ++opens;
    return fd_num_;
}

int FakeDriver::close(int fd) {
    if (!fd_open_ || fd != fd_num_) return fail(EBADF);
    // Closing the owning handle stops streaming and frees the buffers, as vb2 does.
    fd_open_ = false;
    fd_stale_ = false;
    streaming_ = false;
    n_bufs_ = 0;
    queue_order_.clear();
    done_order_.clear();
    sequence_ = 0;
    return 0;
}

int FakeDriver::fstat(int fd, struct stat* st) {
    if (st == nullptr) return fail(EFAULT);
    if (!fd_open_ || fd != fd_num_) return fail(EBADF);
    std::memset(st, 0, sizeof *st);
    st->st_mode = (cfg_.regular_file ? S_IFREG : S_IFCHR) | 0660;
    st->st_rdev = cfg_.regular_file ? 0 : makedev(81, 0);
    return 0;
}

void FakeDriver::adjust(v4l2_pix_format& p) const {
    if (std::find(cfg_.formats.begin(), cfg_.formats.end(), p.pixelformat) == cfg_.formats.end())
        p.pixelformat = cfg_.formats.empty() ? V4L2_PIX_FMT_BGR24 : cfg_.formats[0];
    int w = static_cast<int>(p.width), h = static_cast<int>(p.height);
    if (!cfg_.sizes.empty()) {
        long best = -1;
        int bw = 0, bh = 0;
        for (auto [sw, sh] : cfg_.sizes) {
            const long d = std::labs(static_cast<long>(sw) * sh - static_cast<long>(w) * h);
            if (best < 0 || d < best) best = d, bw = sw, bh = sh;
        }
        w = bw;
        h = bh;
        p.field = V4L2_FIELD_NONE;
    } else {
        w = std::clamp(w, cfg_.min_w, cfg_.max_w) & ~1;
        h = std::clamp(h, cfg_.min_h, cfg_.max_h);
        p.field = h <= cfg_.max_h / 2 ? V4L2_FIELD_BOTTOM : V4L2_FIELD_INTERLACED;
    }
    p.width = static_cast<std::uint32_t>(w);
    p.height = static_cast<std::uint32_t>(h);
    p.bytesperline = static_cast<std::uint32_t>(w * bpp_of(p.pixelformat) + cfg_.bpl_pad);
    p.sizeimage = p.bytesperline * p.height;
    p.colorspace = V4L2_COLORSPACE_SMPTE170M;
    p.ycbcr_enc = V4L2_YCBCR_ENC_DEFAULT;
    p.quantization = V4L2_QUANTIZATION_DEFAULT;
    p.xfer_func = V4L2_XFER_FUNC_DEFAULT;
    p.flags = 0;
    p.priv = V4L2_PIX_FMT_PRIV_MAGIC;  // the core sets it for every single-planar format
}

namespace {
bool known_ioctl(unsigned long r) {
    switch (r) {
        case VIDIOC_QUERYCAP: case VIDIOC_ENUM_FMT: case VIDIOC_G_FMT: case VIDIOC_TRY_FMT:
        case VIDIOC_S_FMT: case VIDIOC_G_PARM: case VIDIOC_S_PARM: case VIDIOC_G_INPUT:
        case VIDIOC_S_INPUT: case VIDIOC_ENUMINPUT: case VIDIOC_S_STD: case VIDIOC_REQBUFS:
        case VIDIOC_QUERYBUF: case VIDIOC_QBUF: case VIDIOC_DQBUF: case VIDIOC_STREAMON:
        case VIDIOC_STREAMOFF: return true;
        default: return false;
    }
}
}  // namespace

int FakeDriver::ioctl(int fd, unsigned long request, void* arg) {
    if (const int e = check_fd(fd)) return fail(e);
    if (request == VIDIOC_LOG_STATUS) return 0;          // the V4L2 core answers it (no argument)
    if (!known_ioctl(request)) return fail(ENOTTY);      // the core checks the command first
    if (arg == nullptr) return fail(EFAULT);
    int err = 0;
    if (take_fault(request, err)) return fail(err);
    return do_ioctl(request, arg);
}

int FakeDriver::do_ioctl(unsigned long request, void* arg) {
    switch (request) {
        case VIDIOC_QUERYCAP: {
            auto* c = static_cast<v4l2_capability*>(arg);
            std::memset(c, 0, sizeof *c);
            set_str(c->driver, sizeof c->driver, cfg_.driver);
            set_str(c->card, sizeof c->card, cfg_.card);
            set_str(c->bus_info, sizeof c->bus_info, cfg_.bus_info);
            c->version = (6u << 16) | (1u << 8);  // 6.1.0
            c->capabilities = cfg_.capabilities;
            c->device_caps = cfg_.device_caps;
            return 0;
        }
        case VIDIOC_ENUM_FMT: {
            auto* d = static_cast<v4l2_fmtdesc*>(arg);
            if (d->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || d->index >= cfg_.formats.size())
                return fail(EINVAL);
            const std::uint32_t index = d->index;
            std::memset(d, 0, sizeof *d);
            d->index = index;
            d->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
            d->pixelformat = cfg_.formats[index];
            // The names the V4L2 core fills in (v4l_fill_fmtdesc).
            const char* name = d->pixelformat == V4L2_PIX_FMT_YUYV    ? "YUYV 4:2:2"
                               : d->pixelformat == V4L2_PIX_FMT_BGR24 ? "24-bit BGR 8-8-8"
                               : d->pixelformat == V4L2_PIX_FMT_RGB24 ? "24-bit RGB 8-8-8"
                                                                      : "Fake format";
            set_str(d->description, sizeof d->description, name);
            return 0;
        }
        case VIDIOC_G_FMT: {
            auto* f = static_cast<v4l2_format*>(arg);
            if (f->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
            f->fmt.pix = fmt_;
            return 0;
        }
        case VIDIOC_TRY_FMT:
        case VIDIOC_S_FMT: {
            auto* f = static_cast<v4l2_format*>(arg);
            if (f->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
            if (request == VIDIOC_S_FMT) {
                ++s_fmt_calls;
                last_sfmt_w = f->fmt.pix.width;
                last_sfmt_h = f->fmt.pix.height;
                last_sfmt_fourcc = f->fmt.pix.pixelformat;
                if (n_bufs_ > 0 || other_owner) return fail(EBUSY);
            }
            adjust(f->fmt.pix);
            if (request == VIDIOC_S_FMT) fmt_ = f->fmt.pix;
            return 0;
        }
        case VIDIOC_G_PARM:
        case VIDIOC_S_PARM: {
            auto* p = static_cast<v4l2_streamparm*>(arg);
            if (p->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
            if (!cfg_.timeperframe) {
                if (request == VIDIOC_S_PARM) return fail(ENOTTY);
                std::memset(&p->parm, 0, sizeof p->parm);
                return 0;
            }
            if (request == VIDIOC_S_PARM && !cfg_.fixed_interval &&
                p->parm.capture.timeperframe.numerator != 0 &&
                p->parm.capture.timeperframe.denominator != 0)
                interval_ = p->parm.capture.timeperframe;
            std::memset(&p->parm, 0, sizeof p->parm);
            p->parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
            p->parm.capture.timeperframe = interval_;
            p->parm.capture.readbuffers = 0;  // no read() I/O
            return 0;
        }
        case VIDIOC_G_INPUT: *static_cast<int*>(arg) = input_; return 0;
        case VIDIOC_S_INPUT: {
            const int i = *static_cast<int*>(arg);
            if (i < 0 || i >= cfg_.inputs) return fail(EINVAL);
            if (streaming_) return fail(EBUSY);
            input_ = i;
            input_set = i;
            return 0;
        }
        case VIDIOC_ENUMINPUT: {
            auto* in = static_cast<v4l2_input*>(arg);
            if (in->index >= static_cast<std::uint32_t>(cfg_.inputs)) return fail(EINVAL);
            const std::uint32_t index = in->index;
            std::memset(in, 0, sizeof *in);
            in->index = index;
            set_str(in->name, sizeof in->name, index == 0 ? "Composite0" : "S-Video");
            in->type = V4L2_INPUT_TYPE_CAMERA;
            in->status = (cfg_.no_signal && in->index == static_cast<std::uint32_t>(input_))
                             ? V4L2_IN_ST_NO_SIGNAL
                             : 0;
            return 0;
        }
        case VIDIOC_S_STD: {
            if (!cfg_.has_std) return fail(ENOTTY);
            const v4l2_std_id id = *static_cast<v4l2_std_id*>(arg);
            if ((id & (V4L2_STD_NTSC | V4L2_STD_PAL)) == 0) return fail(EINVAL);
            std_set = id;
            return 0;
        }
        case VIDIOC_REQBUFS: {
            auto* rb = static_cast<v4l2_requestbuffers*>(arg);
            if (rb->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || rb->memory != V4L2_MEMORY_MMAP)
                return fail(EINVAL);
            if (streaming_ || other_owner) return fail(EBUSY);
            rb->capabilities = V4L2_BUF_CAP_SUPPORTS_MMAP | V4L2_BUF_CAP_SUPPORTS_ORPHANED_BUFS;
            rb->flags = 0;
            std::memset(rb->reserved, 0, sizeof rb->reserved);
            n_bufs_ = 0;
            queue_order_.clear();
            done_order_.clear();
            if (rb->count == 0) return 0;
            int n = std::clamp(static_cast<int>(rb->count), cfg_.min_buffers, cfg_.max_buffers);
            if (cfg_.grant >= 0) n = cfg_.grant;
            n = std::min(n, kPool);
            if (fmt_.sizeimage > kBufBytes) return fail(ENOMEM);
            for (int i = 0; i < n; ++i) {
                Buf& b = bufs_[i];
                b = Buf{};
                b.info.index = static_cast<std::uint32_t>(i);
                b.info.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
                b.info.memory = V4L2_MEMORY_MMAP;
                b.info.length = fmt_.sizeimage;
                b.info.m.offset = static_cast<std::uint32_t>(i) * kOffsetStep;
                b.info.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
            }
            n_bufs_ = n;
            rb->count = static_cast<std::uint32_t>(n);
            return 0;
        }
        case VIDIOC_QUERYBUF: {
            auto* b = static_cast<v4l2_buffer*>(arg);
            if (b->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b->index >= static_cast<std::uint32_t>(n_bufs_))
                return fail(EINVAL);
            const Buf& q = bufs_[b->index];
            *b = q.info;
            b->flags &= ~(V4L2_BUF_FLAG_QUEUED | V4L2_BUF_FLAG_DONE);
            if (q.state == BufState::queued) b->flags |= V4L2_BUF_FLAG_QUEUED;
            if (q.state == BufState::done) b->flags |= V4L2_BUF_FLAG_DONE;
            if (q.mapped) b->flags |= V4L2_BUF_FLAG_MAPPED;
            return 0;
        }
        case VIDIOC_QBUF: {
            auto* b = static_cast<v4l2_buffer*>(arg);
            ++qbufs;
            if (b->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b->memory != V4L2_MEMORY_MMAP ||
                b->index >= static_cast<std::uint32_t>(n_bufs_))
                return fail(EINVAL);
            Buf& buf = bufs_[b->index];
            if (buf.state != BufState::user) return fail(EINVAL);
            buf.state = BufState::queued;
            queue_order_.push_back(static_cast<int>(b->index));
            *b = buf.info;  // no cache hints supported: the hint flags come back cleared
            b->flags = (b->flags & ~(V4L2_BUF_FLAG_DONE | V4L2_BUF_FLAG_ERROR)) |
                       V4L2_BUF_FLAG_QUEUED | (buf.mapped ? V4L2_BUF_FLAG_MAPPED : 0u);
            return 0;
        }
        case VIDIOC_DQBUF: {
            auto* b = static_cast<v4l2_buffer*>(arg);
            ++dqbufs;
            if (b->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b->memory != V4L2_MEMORY_MMAP)
                return fail(EINVAL);
            if (!streaming_) return fail(EINVAL);
            if (done_order_.empty()) return fail(EAGAIN);
            const int i = done_order_.front();
            done_order_.erase(done_order_.begin());
            bufs_[i].state = BufState::user;
            *b = bufs_[i].info;
            b->flags &= ~(V4L2_BUF_FLAG_DONE | V4L2_BUF_FLAG_QUEUED);  // now the program's
            if (bufs_[i].mapped) b->flags |= V4L2_BUF_FLAG_MAPPED;
            return 0;
        }
        case VIDIOC_STREAMON: {
            if (*static_cast<std::uint32_t*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
            if (n_bufs_ == 0) return fail(EINVAL);
            streaming_ = true;
            ++streamons;
            return 0;
        }
        case VIDIOC_STREAMOFF: {
            if (*static_cast<std::uint32_t*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
            ++streamoffs;
            streaming_ = false;
            for (int i = 0; i < n_bufs_; ++i) bufs_[i].state = BufState::user;
            queue_order_.clear();
            done_order_.clear();
            sequence_ = 0;
            return 0;
        }
        default: return fail(ENOTTY);
    }
}

void* FakeDriver::mmap(void* addr, std::size_t len, int prot, int flags, int fd, off_t off) {
    (void)addr;
    if (const int e = check_fd(fd)) {
        errno = e;
        return MAP_FAILED;
    }
    const std::uint32_t i = static_cast<std::uint32_t>(off) / kOffsetStep;
    if (!(flags & MAP_SHARED) || !(prot & PROT_READ) || off % kOffsetStep != 0 ||
        i >= static_cast<std::uint32_t>(n_bufs_) || len > bufs_[i].info.length) {
        errno = EINVAL;
        return MAP_FAILED;
    }
    bufs_[i].mapped = true;
    ++mapped_;
    return pool_.data() + static_cast<std::size_t>(i) * kBufBytes;
}

int FakeDriver::munmap(void* addr, std::size_t len) {
    auto* p = static_cast<std::uint8_t*>(addr);
    if (p < pool_.data() || p >= pool_.data() + pool_.size() || len == 0 ||
        (p - pool_.data()) % static_cast<std::ptrdiff_t>(kBufBytes) != 0)
        return fail(EINVAL);
    --mapped_;
    return 0;
}

int FakeDriver::poll(struct pollfd* fds, nfds_t n, int timeout_ms) {
    if (fds == nullptr || n != 1) return fail(EINVAL);
    last_poll_timeout_ms = timeout_ms;
    max_poll_timeout_ms = std::max(max_poll_timeout_ms, timeout_ms);
    if (poll_fault_times_ > 0) {
        --poll_fault_times_;
        return fail(poll_fault_err_);
    }
    if (on_poll) on_poll();
    fds[0].revents = 0;
    if (force_revents != 0) {
        fds[0].revents = force_revents;
        force_revents = 0;
        return 1;
    }
    if (!fd_open_ || fds[0].fd != fd_num_) {
        fds[0].revents = POLLNVAL;
        return 1;
    }
    if (fd_stale_ || !plugged_) {
        fds[0].revents = POLLERR | POLLHUP;
        return 1;
    }
    if (!streaming_ || (queue_order_.empty() && done_order_.empty())) {
        fds[0].revents = POLLERR;
        return 1;
    }
    if (!done_order_.empty()) {
        fds[0].revents = POLLIN | POLLRDNORM;
        return 1;
    }
    mono_us += static_cast<hal::Micros>(timeout_ms) * 1000;  // the wait passes
    return 0;
}

void FakeDriver::fill(std::uint8_t* dst, std::uint32_t n) const {
    const int w = static_cast<int>(fmt_.width), h = static_cast<int>(fmt_.height);
    const int bpl = static_cast<int>(fmt_.bytesperline);
    for (int y = 0; y < h; ++y) {
        std::uint8_t* row = dst + static_cast<std::size_t>(y) * static_cast<std::size_t>(bpl);
        std::memset(row, 0xEE, static_cast<std::size_t>(bpl));  // padding must never be read
        if (scene != nullptr) {
            fill_scene_row(row, y);
            continue;
        }
        for (int x = 0; x < w; ++x) {
            if (fmt_.pixelformat == V4L2_PIX_FMT_YUYV) {
                row[2 * x] = pattern_y(n, x, y);
                row[2 * x + 1] = (x % 2 == 0) ? pattern_u(n, x / 2, y) : pattern_v(n, x / 2, y);
            } else {
                const vision::Rgb8 c = pattern_rgb(n, x, y);
                const bool bgr = fmt_.pixelformat == V4L2_PIX_FMT_BGR24;
                row[3 * x] = bgr ? c.b : c.r;
                row[3 * x + 1] = c.g;
                row[3 * x + 2] = bgr ? c.r : c.b;
            }
        }
    }
}

void FakeDriver::fill_scene_row(std::uint8_t* row, int y) const {
    const int w = static_cast<int>(fmt_.width), h = static_cast<int>(fmt_.height);
    const int sy = y * scene->height / h;
    auto at = [&](int x) { return scene->at(x * scene->width / w, sy); };
    if (fmt_.pixelformat == V4L2_PIX_FMT_YUYV) {
        // BT.601 studio range, chroma of the pair's mean, as a grabber's encoder makes it.
        auto luma = [](vision::Rgb8 c) {
            return static_cast<std::uint8_t>(16 + (65.481 * c.r + 128.553 * c.g + 24.966 * c.b) / 255.0 + 0.5);
        };
        for (int x = 0; x + 1 < w; x += 2) {
            const vision::Rgb8 a = at(x), b = at(x + 1);
            const double r = (a.r + b.r) / 2.0, g = (a.g + b.g) / 2.0, bl = (a.b + b.b) / 2.0;
            row[2 * x] = luma(a);
            row[2 * x + 2] = luma(b);
            row[2 * x + 1] = static_cast<std::uint8_t>(128 + (-37.797 * r - 74.203 * g + 112.0 * bl) / 255.0 + 0.5);
            row[2 * x + 3] = static_cast<std::uint8_t>(128 + (112.0 * r - 93.786 * g - 18.214 * bl) / 255.0 + 0.5);
        }
        return;
    }
    const bool bgr = fmt_.pixelformat == V4L2_PIX_FMT_BGR24;
    for (int x = 0; x < w; ++x) {
        const vision::Rgb8 c = at(x);
        row[3 * x] = bgr ? c.b : c.r;
        row[3 * x + 1] = c.g;
        row[3 * x + 2] = bgr ? c.r : c.b;
    }
}

bool FakeDriver::deliver(std::uint32_t extra_flags) {
    if (!plugged_ || !streaming_) return false;
    const std::uint32_t seq = sequence_++;
    if (queue_order_.empty()) return false;  // no buffer to capture into: the frame is lost
    const int i = queue_order_.front();
    queue_order_.erase(queue_order_.begin());
    Buf& b = bufs_[i];
    fill(pool_.data() + static_cast<std::size_t>(i) * kBufBytes, seq);
    b.info.bytesused = short_next_ ? short_next_ : fmt_.sizeimage;
    short_next_ = 0;
    b.info.flags = (monotonic_stamps ? V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC
                                     : V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN) |
                   V4L2_BUF_FLAG_DONE | extra_flags;
    b.info.field = fmt_.field;
    b.info.timestamp.tv_sec = static_cast<time_t>(mono_us / 1000000);
    b.info.timestamp.tv_usec = static_cast<suseconds_t>(mono_us % 1000000);
    b.info.sequence = seq;
    b.state = BufState::done;
    done_order_.push_back(i);
    return true;
}

}  // namespace fake_v4l2
