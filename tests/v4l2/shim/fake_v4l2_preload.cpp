// LD_PRELOAD shim: puts the in-process fake V4L2 driver (tests/v4l2/fake_v4l2) under an
// unchanged binary, so the real grabber code path (libc open/ioctl/mmap/poll) runs against it.
// The device fd is a real timerfd ticking at the frame rate (so poll/select wake up), frames are
// captured on each tick, buffers live in the fake's pool. Environment:
//   FAKE_V4L2_DEVICE   node path to fake (default /dev/video0)
//   FAKE_V4L2_FPS      frame rate (default 29.97)
//   FAKE_V4L2_FORMATS  comma-separated fourccs the driver offers (default BGR3,YUYV)
//   FAKE_V4L2_SIZES    e.g. 320x240,640x480: UVC-style discrete sizes (default: analog scaling)
//   FAKE_V4L2_UNPLUG_S / FAKE_V4L2_REPLUG_S  seconds after the first open to unplug / replug
//   FAKE_V4L2_FEED     a frame feed file (tools/v4l2feed/feed.hpp, written e.g. by tools/sim_v4l2
//                      from the simulated field): frames show its picture, one each time a new
//                      one is written (not on the timer), stamped with its exposure age as it is
//                      dequeued
// Limits: one open handle at a time; select() sees only the timer tick; no libv4l2 (its raw
// syscalls bypass the shim).
#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

// The shim is one shared object: the fake driver is compiled in.
#include "tests/v4l2/fake_v4l2.cpp"
#include "tools/v4l2feed/feed.hpp"

namespace {

template <class F>
F next_fn(const char* name) {
    return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

using open_t = int (*)(const char*, int, ...);
using openat_t = int (*)(int, const char*, int, ...);
using close_t = int (*)(int);
using ioctl_t = int (*)(int, unsigned long, ...);
using mmap_t = void* (*)(void*, size_t, int, int, int, off_t);
using munmap_t = int (*)(void*, size_t);
using fstat_t = int (*)(int, struct stat*);
using stat_t = int (*)(const char*, struct stat*);
using poll_t = int (*)(struct pollfd*, nfds_t, int);
using fopen_t = FILE* (*)(const char*, const char*);

// v4l-utils find out what a node is from sysfs (the uevent of its char major:minor).
constexpr char kUeventPath[] = "/sys/dev/char/81:0/uevent";
constexpr char kUevent[] = "MAJOR=81\nMINOR=0\nDEVNAME=video0\n";

struct Shim {
    fake_v4l2::FakeDriver* drv = nullptr;
    std::string path = "/dev/video0";
    double fps = 29.97;
    int real_fd = -1;  // the timerfd the program holds
    int fake_fd = -1;
    hal::Micros first_open_us = -1, unplug_us = -1, replug_us = -1;
    std::string feed_path;                       // FAKE_V4L2_FEED
    const v4l2feed::Frame* feed = nullptr;       // mapped at the first look after it exists
    std::uint32_t feed_seen = 0;
    hal::Micros feed_age_us = 0;                 // of the frame captured last
    vision::CaptureImage scene;
};

hal::Micros mono_us() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<hal::Micros>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

Shim& shim() {
    static Shim s = [] {
        Shim x;
        if (const char* p = std::getenv("FAKE_V4L2_DEVICE")) x.path = p;
        if (const char* f = std::getenv("FAKE_V4L2_FPS")) x.fps = std::atof(f);
        if (x.fps <= 0) x.fps = 29.97;
        fake_v4l2::DeviceConfig dc;
        dc.path = x.path;
        if (const char* f = std::getenv("FAKE_V4L2_FORMATS")) {
            dc.formats.clear();
            for (const char* q = f; std::strlen(q) >= 4; q += 4) {
                dc.formats.push_back(v4l2_fourcc(q[0], q[1], q[2], q[3]));
                if (q[4] != ',') break;
                ++q;
            }
        }
        if (const char* z = std::getenv("FAKE_V4L2_SIZES")) {
            int w = 0, h = 0, n = 0;
            for (const char* q = z; std::sscanf(q, "%dx%d%n", &w, &h, &n) == 2; q += n) {
                dc.sizes.push_back({w, h});
                if (q[n] != ',') break;
                ++q;
            }
        }
        dc.fixed_interval = dc.sizes.empty();
        if (const char* u = std::getenv("FAKE_V4L2_UNPLUG_S")) x.unplug_us = static_cast<hal::Micros>(std::atof(u) * 1e6);
        if (const char* r = std::getenv("FAKE_V4L2_REPLUG_S")) x.replug_us = static_cast<hal::Micros>(std::atof(r) * 1e6);
        if (const char* fd = std::getenv("FAKE_V4L2_FEED")) x.feed_path = fd;
        x.drv = new fake_v4l2::FakeDriver(dc);
        return x;
    }();
    return s;
}

bool is_fake_path(const char* p) { return p != nullptr && shim().path == p; }
bool is_ours(int fd) { return fd >= 0 && fd == shim().real_fd; }

// A new frame in the feed: captured now, stamped when it was exposed.
void pump_feed(hal::Micros now) {
    Shim& s = shim();
    if (s.feed == nullptr) {
        const int fd = ::open(s.feed_path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) return;
        void* p = ::mmap(nullptr, sizeof(v4l2feed::Frame), PROT_READ, MAP_SHARED, fd, 0);
        ::close(fd);
        if (p == MAP_FAILED) return;
        s.feed = static_cast<const v4l2feed::Frame*>(p);
    }
    const v4l2feed::Frame& f = *s.feed;
    if (std::memcmp(f.magic, v4l2feed::kMagic, sizeof f.magic) != 0 || f.sequence == s.feed_seen) return;
    s.feed_seen = f.sequence;
    s.feed_age_us = f.age_us;
    s.scene.set_size(160, 120);
    std::memcpy(s.scene.px, f.rgb, sizeof f.rgb);
    s.drv->scene = &s.scene;
    s.drv->mono_us = now - f.age_us;
    s.drv->deliver();
    s.drv->mono_us = now;
}

// The unplug script and the frames the timer has ticked since the last look.
void pump() {
    Shim& s = shim();
    const hal::Micros now = mono_us();
    if (s.first_open_us >= 0) {
        const hal::Micros t = now - s.first_open_us;
        if (s.unplug_us >= 0 && t >= s.unplug_us && (s.replug_us < 0 || t < s.replug_us) &&
            s.drv->plugged())
            s.drv->unplug();
        if (s.replug_us >= 0 && t >= s.replug_us && !s.drv->plugged()) {
            s.drv->replug();
            s.unplug_us = s.replug_us = -1;  // once
        }
    }
    if (s.real_fd < 0) return;
    std::uint64_t ticks = 0;
    const bool ticked = read(s.real_fd, &ticks, sizeof ticks) == sizeof ticks;
    if (!s.feed_path.empty()) {
        pump_feed(now);  // the feed, not the timer, says when a frame arrives
        return;
    }
    if (!ticked) return;
    for (std::uint64_t i = 0; i < ticks && i < 64; ++i) {
        s.drv->mono_us = now;
        s.drv->deliver();
    }
}

short fake_revents() {
    const fake_v4l2::FakeDriver& d = *shim().drv;
    if (d.fd_lost()) return POLLERR | POLLHUP;
    if (!d.streaming() || d.queued() == 0) return POLLERR;
    if (d.done() > 0) return POLLIN | POLLRDNORM;
    return 0;
}

int open_fake(const char* path, int flags) {
    Shim& s = shim();
    pump();
    const int ffd = s.drv->open(path, flags);
    if (ffd < 0) return -1;
    const int tfd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (tfd < 0) {
        const int e = errno;
        s.drv->close(ffd);
        errno = e;
        return -1;
    }
    const long period_ns = static_cast<long>(1e9 / s.fps);
    itimerspec it{};
    it.it_interval.tv_sec = period_ns / 1000000000L;
    it.it_interval.tv_nsec = period_ns % 1000000000L;
    it.it_value = it.it_interval;
    timerfd_settime(tfd, 0, &it, nullptr);
    s.real_fd = tfd;
    s.fake_fd = ffd;
    if (s.first_open_us < 0) s.first_open_us = mono_us();
    return tfd;
}

// A real fd behind the FILE: libstdc++'s ifstream reads with read(fileno(f)).
FILE* uevent_file() {
    const int fd = memfd_create("fake-v4l2-uevent", MFD_CLOEXEC);
    if (fd < 0) return nullptr;
    if (write(fd, kUevent, sizeof kUevent - 1) != static_cast<ssize_t>(sizeof kUevent - 1) ||
        lseek(fd, 0, SEEK_SET) != 0) {
        ::close(fd);
        return nullptr;
    }
    return fdopen(fd, "r");
}

int mode_arg(int flags, va_list ap) {
    return (flags & (O_CREAT | O_TMPFILE)) ? va_arg(ap, int) : 0;
}

}  // namespace

extern "C" {

int open(const char* path, int flags, ...) {
    va_list ap;
    va_start(ap, flags);
    const int mode = mode_arg(flags, ap);
    va_end(ap);
    if (is_fake_path(path)) return open_fake(path, flags);
    static open_t real = next_fn<open_t>("open");
    return real(path, flags, mode);
}

int open64(const char* path, int flags, ...) {
    va_list ap;
    va_start(ap, flags);
    const int mode = mode_arg(flags, ap);
    va_end(ap);
    if (is_fake_path(path)) return open_fake(path, flags);
    static open_t real = next_fn<open_t>("open64");
    return real(path, flags, mode);
}

int __open_2(const char* path, int flags) { return open(path, flags); }
int __open64_2(const char* path, int flags) { return open64(path, flags); }

int openat(int dirfd, const char* path, int flags, ...) {
    va_list ap;
    va_start(ap, flags);
    const int mode = mode_arg(flags, ap);
    va_end(ap);
    if (is_fake_path(path)) return open_fake(path, flags);
    static openat_t real = next_fn<openat_t>("openat");
    return real(dirfd, path, flags, mode);
}

int openat64(int dirfd, const char* path, int flags, ...) {
    va_list ap;
    va_start(ap, flags);
    const int mode = mode_arg(flags, ap);
    va_end(ap);
    if (is_fake_path(path)) return open_fake(path, flags);
    static openat_t real = next_fn<openat_t>("openat64");
    return real(dirfd, path, flags, mode);
}

int __openat_2(int dirfd, const char* path, int flags) { return openat(dirfd, path, flags); }
int __openat64_2(int dirfd, const char* path, int flags) { return openat64(dirfd, path, flags); }

int close(int fd) {
    static close_t real = next_fn<close_t>("close");
    if (is_ours(fd)) {
        Shim& s = shim();
        s.drv->close(s.fake_fd);
        s.real_fd = s.fake_fd = -1;
    }
    return real(fd);
}

int ioctl(int fd, unsigned long request, ...) {
    va_list ap;
    va_start(ap, request);
    void* arg = va_arg(ap, void*);
    va_end(ap);
    if (is_ours(fd)) {
        pump();
        const int r = shim().drv->ioctl(shim().fake_fd, request, arg);
        if (r == 0 && request == VIDIOC_DQBUF && !shim().feed_path.empty()) {
            // A fed frame's stamp is taken as it leaves the driver: exposed age_us ago, so the
            // grabber's age-based conversion sees the render's own time however long the wait.
            const hal::Micros t = mono_us() - shim().feed_age_us;
            v4l2_buffer* b = static_cast<v4l2_buffer*>(arg);
            b->timestamp.tv_sec = static_cast<time_t>(t / 1000000);
            b->timestamp.tv_usec = static_cast<suseconds_t>(t % 1000000);
        }
        return r;
    }
    static ioctl_t real = next_fn<ioctl_t>("ioctl");
    return real(fd, request, arg);
}

void* mmap(void* addr, size_t len, int prot, int flags, int fd, off_t off) {
    if (is_ours(fd)) return shim().drv->mmap(addr, len, prot, flags, shim().fake_fd, off);
    static mmap_t real = next_fn<mmap_t>("mmap");
    return real(addr, len, prot, flags, fd, off);
}

void* mmap64(void* addr, size_t len, int prot, int flags, int fd, off_t off) {
    return mmap(addr, len, prot, flags, fd, off);
}

int munmap(void* addr, size_t len) {
    if (shim().drv != nullptr && shim().drv->munmap(addr, len) == 0) return 0;
    static munmap_t real = next_fn<munmap_t>("munmap");
    return real(addr, len);
}

int fstat(int fd, struct stat* st) {
    if (is_ours(fd)) return shim().drv->fstat(shim().fake_fd, st);
    static fstat_t real = next_fn<fstat_t>("fstat");
    return real(fd, st);
}

int fstat64(int fd, struct stat64* st) {
    return fstat(fd, reinterpret_cast<struct stat*>(st));  // identical layout on 64-bit
}

int stat(const char* path, struct stat* st) {
    if (is_fake_path(path)) {
        if (!shim().drv->plugged()) {
            errno = ENOENT;
            return -1;
        }
        std::memset(st, 0, sizeof *st);
        st->st_mode = S_IFCHR | 0660;
        st->st_rdev = makedev(81, 0);
        return 0;
    }
    static stat_t real = next_fn<stat_t>("stat");
    return real(path, st);
}

int stat64(const char* path, struct stat64* st) {
    return stat(path, reinterpret_cast<struct stat*>(st));
}

FILE* fopen(const char* path, const char* mode) {
    if (path != nullptr && std::strcmp(path, kUeventPath) == 0)
        return uevent_file();
    static fopen_t real = next_fn<fopen_t>("fopen");
    return real(path, mode);
}

FILE* fopen64(const char* path, const char* mode) {
    if (path != nullptr && std::strcmp(path, kUeventPath) == 0)
        return uevent_file();
    static fopen_t real = next_fn<fopen_t>("fopen64");
    return real(path, mode);
}

int poll(struct pollfd* fds, nfds_t n, int timeout_ms) {
    static poll_t real = next_fn<poll_t>("poll");
    int ours = -1;
    for (nfds_t i = 0; i < n; ++i)
        if (is_ours(fds[i].fd)) ours = static_cast<int>(i);
    if (ours < 0) return real(fds, n, timeout_ms);
    pump();
    short rev = fake_revents();
    if (rev == 0) {
        const int r = real(fds, n, timeout_ms);  // the timerfd wakes us at the next frame
        if (r < 0) return r;
        pump();
        rev = fake_revents();
    } else if (n > 1) {
        fds[ours].fd = -fds[ours].fd - 1;  // skip ours in the real look at the others
        real(fds, n, 0);
        fds[ours].fd = -fds[ours].fd - 1;
    }
    fds[ours].revents = static_cast<short>(rev & (fds[ours].events | POLLERR | POLLHUP | POLLNVAL));
    int count = 0;
    for (nfds_t i = 0; i < n; ++i) count += fds[i].revents != 0;
    return count;
}

}  // extern "C"
