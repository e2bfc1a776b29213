// The real syscall seam: straight calls into libc.
#include "hal/v4l2/sys.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <ctime>

namespace hal::v4l2 {
namespace {

class LibcSys final : public Sys {
public:
    int open(const char* path, int flags) override { return ::open(path, flags); }
    int close(int fd) override { return ::close(fd); }
    int fstat(int fd, struct stat* st) override { return ::fstat(fd, st); }
    int ioctl(int fd, unsigned long request, void* arg) override {
        return ::ioctl(fd, request, arg);
    }
    void* mmap(void* addr, std::size_t len, int prot, int flags, int fd, off_t off) override {
        return ::mmap(addr, len, prot, flags, fd, off);
    }
    int munmap(void* addr, std::size_t len) override { return ::munmap(addr, len); }
    int poll(struct pollfd* fds, nfds_t n, int timeout_ms) override {
        return ::poll(fds, n, timeout_ms);
    }
    Micros monotonic_us() override {
        timespec ts{};
        clock_gettime(CLOCK_MONOTONIC, &ts);
        return static_cast<Micros>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
    }
};

}  // namespace

Sys& libc_sys() {
    static LibcSys sys;
    return sys;
}

}  // namespace hal::v4l2
