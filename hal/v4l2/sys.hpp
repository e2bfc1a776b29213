// The syscall seam of the V4L2 grabber: open/close/fstat/ioctl/mmap/munmap/poll and the kernel's
// monotonic clock behind one interface, so tests can put an in-process fake driver under it.
#pragma once
#include <poll.h>
#include <sys/stat.h>
#include <sys/types.h>

#include <cstddef>

#include "hal/clock.hpp"

namespace hal::v4l2 {

// Every call behaves like its libc namesake: -1 (or MAP_FAILED) with errno set on failure.
class Sys {
public:
    virtual ~Sys() = default;
    virtual int open(const char* path, int flags) = 0;
    virtual int close(int fd) = 0;
    virtual int fstat(int fd, struct stat* st) = 0;
    virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
    virtual void* mmap(void* addr, std::size_t len, int prot, int flags, int fd, off_t off) = 0;
    virtual int munmap(void* addr, std::size_t len) = 0;
    virtual int poll(struct pollfd* fds, nfds_t n, int timeout_ms) = 0;
    // CLOCK_MONOTONIC in microseconds: the clock V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC stamps use.
    virtual Micros monotonic_us() = 0;
};

// The real kernel. One instance serves every camera (it has no state).
Sys& libc_sys();

}  // namespace hal::v4l2
