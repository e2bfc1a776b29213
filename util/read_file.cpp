// Reading a whole input file (config, model) at start-up, refusing what is not a regular file.
#include "util/read_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace util {

bool read_regular_file(const char* path, std::size_t max_bytes, std::string& out, std::string& error) {
    out.clear();
    auto fail = [&](const std::string& why) {
        error = std::string(path) + ": " + why;
        return false;
    };
    const auto kind = [](mode_t m) -> const char* {
        if (S_ISDIR(m)) return "is a directory, not a file";
        if (S_ISCHR(m)) return "is a character device, not a regular file";
        if (S_ISBLK(m)) return "is a block device, not a regular file";
        if (S_ISFIFO(m)) return "is a FIFO, not a regular file";
        if (S_ISSOCK(m)) return "is a socket, not a regular file";
        return "is not a regular file";
    };
    struct stat st {};
    if (::stat(path, &st) != 0) return fail(std::string("cannot open: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) return fail(kind(st.st_mode));
    // O_NONBLOCK: a FIFO swapped in after the stat must not block the open.
    const int fd = ::open(path, O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) return fail(std::string("cannot open: ") + std::strerror(errno));
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        return fail(kind(st.st_mode));
    }
    if (static_cast<std::size_t>(st.st_size) > max_bytes) {
        ::close(fd);
        return fail("file is " + std::to_string(st.st_size) + " bytes, over the maximum of " +
                    std::to_string(max_bytes));
    }
    char buf[8192];
    for (;;) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int e = errno;
            ::close(fd);
            return fail(std::string("cannot read: ") + std::strerror(e));
        }
        if (n == 0) break;
        if (out.size() + static_cast<std::size_t>(n) > max_bytes) {
            ::close(fd);
            return fail("file grew over the maximum of " + std::to_string(max_bytes) + " bytes while read");
        }
        out.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fd);
    return true;
}

}  // namespace util
