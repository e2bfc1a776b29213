// P6 reader and writer: header "P6 <w> <h> 255" with comments, then w*h*3 bytes RGB. The reader
// uses open/read into a static buffer (no stdio, no heap: it runs in the capture stage).
#include "hal/replay/ppm.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hal::replay {

namespace {

constexpr int kMaxW = 640, kMaxH = 480;
constexpr std::size_t kMaxFile = static_cast<std::size_t>(kMaxW) * kMaxH * 3 + 4096;
unsigned char g_file[kMaxFile + 1];  // the whole file; one byte more tells "too large"

struct In {
    const unsigned char* p;
    std::size_t n, pos = 0;
    int get() { return pos < n ? p[pos++] : EOF; }
};

// Whitespace and '#' comments, then an unsigned decimal; -1 when there is none.
long header_number(In& in) {
    int c = in.get();
    for (;;) {
        while (c != EOF && std::isspace(c)) c = in.get();
        if (c != '#') break;
        while (c != EOF && c != '\n') c = in.get();
    }
    if (c == EOF || !std::isdigit(c)) return -1;
    long v = 0;
    while (c != EOF && std::isdigit(c)) {
        v = v * 10 + (c - '0');
        if (v > 1000000) return -1;
        c = in.get();
    }
    // exactly one whitespace byte ends the number (after maxval it separates the raster)
    if (c == EOF || !std::isspace(c)) return -1;
    return v;
}

bool fail(std::string& error, const char* path, std::size_t byte, const char* what) {
    char buf[96];
    std::snprintf(buf, sizeof buf, ": byte %zu: ", byte);
    error = std::string(path) + buf + what;
    return false;
}

}  // namespace

bool read_ppm(const char* path, vision::CaptureImage& out, std::string& error) {
    const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        error = std::string(path) + ": " + std::strerror(errno);
        return false;
    }
    std::size_t n = 0;
    for (;;) {
        const ssize_t r = ::read(fd, g_file + n, sizeof g_file - n);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            const int e = errno;
            ::close(fd);
            error = std::string(path) + ": read: " + std::strerror(e);
            return false;
        }
        if (r == 0 || (n += static_cast<std::size_t>(r)) == sizeof g_file) break;
    }
    ::close(fd);
    if (n > kMaxFile) return fail(error, path, kMaxFile, "larger than a 640x480 PPM");
    In in{g_file, n};
    if (in.get() != 'P' || in.get() != '6') return fail(error, path, 0, "not a binary PPM (P6)");
    const long w = header_number(in), h = header_number(in), maxval = header_number(in);
    if (w <= 0 || h <= 0 || maxval < 0) return fail(error, path, in.pos, "bad PPM header (want P6 WIDTH HEIGHT 255)");
    if (maxval != 255) return fail(error, path, in.pos, "maxval is not 255 (16-bit PPM is not read)");
    const int sx = static_cast<int>(w / vision::kCaptureWidth), sy = static_cast<int>(h / vision::kCaptureHeight);
    if (w % vision::kCaptureWidth || h % vision::kCaptureHeight || w > kMaxW || h > kMaxH)
        return fail(error, path, in.pos, "size is not 160x120 or an integer multiple up to 640x480");
    const std::size_t row_bytes = static_cast<std::size_t>(w) * 3;
    if (n - in.pos < row_bytes * static_cast<std::size_t>(h)) return fail(error, path, n, "file ends inside the raster");
    const unsigned char* raster = g_file + in.pos;
    out.set_size(vision::kCaptureWidth, vision::kCaptureHeight);
    if (sx == 1 && sy == 1) {
        // The capture size: the raster is the image's own layout (packed RGB rows).
        static_assert(sizeof(vision::Rgb8) == 3, "packed RGB");
        static_assert(vision::CaptureImage::kStride == vision::kCaptureWidth, "rows back to back");
        std::memcpy(out.px, raster, row_bytes * vision::kCaptureHeight);
        return true;
    }
    const unsigned cells = static_cast<unsigned>(sx * sy);
    for (int y = 0; y < vision::kCaptureHeight; ++y) {
        const unsigned char* rows = raster + static_cast<std::size_t>(y) * sy * row_bytes;
        vision::Rgb8* dst = out.row(y);
        for (int x = 0; x < vision::kCaptureWidth; ++x) {
            unsigned r = 0, g = 0, b = 0;
            for (int j = 0; j < sy; ++j)
                for (int i = 0; i < sx; ++i) {
                    const unsigned char* p = rows + j * row_bytes + static_cast<std::size_t>(x * sx + i) * 3;
                    r += p[0];
                    g += p[1];
                    b += p[2];
                }
            dst[x] = vision::Rgb8{static_cast<std::uint8_t>((r + cells / 2) / cells), static_cast<std::uint8_t>((g + cells / 2) / cells),
                                  static_cast<std::uint8_t>((b + cells / 2) / cells)};
        }
    }
    return true;
}

bool write_ppm(const char* path, const vision::CaptureImage& im, std::string& error) {
    std::FILE* f = std::fopen(path, "wb");
    if (!f) {
        error = std::string(path) + ": " + std::strerror(errno);
        return false;
    }
    std::fprintf(f, "P6\n%d %d\n255\n", im.width, im.height);
    bool ok = true;
    for (int y = 0; y < im.height && ok; ++y)
        ok = std::fwrite(im.row(y), 3, static_cast<std::size_t>(im.width), f) == static_cast<std::size_t>(im.width);
    if (std::fclose(f) != 0) ok = false;
    if (!ok) error = std::string(path) + ": write failed: " + std::strerror(errno);
    return ok;
}

}  // namespace hal::replay
