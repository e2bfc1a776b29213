// P6 reader and writer: header "P6 <w> <h> 255" with comments, then w*h*3 bytes RGB.
#include "hal/replay/ppm.hpp"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hal::replay {

namespace {

constexpr int kMaxW = 640, kMaxH = 480;
unsigned char g_row[kMaxW * 3 * 4];  // up to 4 source rows of the widest frame

struct In {
    std::FILE* f;
    long pos = 0;
    int get() {
        const int c = std::fgetc(f);
        if (c != EOF) ++pos;
        return c;
    }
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

bool fail(std::string& error, const char* path, long byte, const char* what) {
    char buf[96];
    std::snprintf(buf, sizeof buf, ": byte %ld: ", byte);
    error = std::string(path) + buf + what;
    return false;
}

}  // namespace

bool read_ppm(const char* path, vision::CaptureImage& out, std::string& error) {
    std::FILE* f = std::fopen(path, "rb");
    if (!f) {
        error = std::string(path) + ": " + std::strerror(errno);
        return false;
    }
    In in{f};
    bool ok = false;
    do {
        if (in.get() != 'P' || in.get() != '6') {
            fail(error, path, 0, "not a binary PPM (P6)");
            break;
        }
        const long w = header_number(in), h = header_number(in), maxval = header_number(in);
        if (w <= 0 || h <= 0 || maxval < 0) {
            fail(error, path, in.pos, "bad PPM header (want P6 WIDTH HEIGHT 255)");
            break;
        }
        if (maxval != 255) {
            fail(error, path, in.pos, "maxval is not 255 (16-bit PPM is not read)");
            break;
        }
        const int sx = static_cast<int>(w / vision::kCaptureWidth), sy = static_cast<int>(h / vision::kCaptureHeight);
        if (w % vision::kCaptureWidth || h % vision::kCaptureHeight || w > kMaxW || h > kMaxH || sy > 4) {
            fail(error, path, in.pos, "size is not 160x120 or an integer multiple up to 640x480");
            break;
        }
        out.set_size(vision::kCaptureWidth, vision::kCaptureHeight);
        const std::size_t row_bytes = static_cast<std::size_t>(w) * 3;
        bool short_read = false;
        if (sx == 1 && sy == 1) {
            // The capture size: the raster is the image's own layout (packed RGB rows).
            static_assert(sizeof(vision::Rgb8) == 3, "packed RGB");
            static_assert(vision::CaptureImage::kStride == vision::kCaptureWidth, "rows back to back");
            if (std::fread(out.px, 1, row_bytes * vision::kCaptureHeight, f) != row_bytes * vision::kCaptureHeight) {
                fail(error, path, std::ftell(f), "file ends inside the raster");
                break;
            }
            ok = true;
            break;
        }
        for (int y = 0; y < vision::kCaptureHeight && !short_read; ++y) {
            if (std::fread(g_row, 1, row_bytes * sy, f) != row_bytes * sy) {
                short_read = true;
                break;
            }
            vision::Rgb8* dst = out.row(y);
            for (int x = 0; x < vision::kCaptureWidth; ++x) {
                unsigned r = 0, g = 0, b = 0;
                for (int j = 0; j < sy; ++j)
                    for (int i = 0; i < sx; ++i) {
                        const unsigned char* p = g_row + j * row_bytes + static_cast<std::size_t>(x * sx + i) * 3;
                        r += p[0];
                        g += p[1];
                        b += p[2];
                    }
                const unsigned n = static_cast<unsigned>(sx * sy);
                dst[x] = vision::Rgb8{static_cast<std::uint8_t>((r + n / 2) / n), static_cast<std::uint8_t>((g + n / 2) / n),
                                      static_cast<std::uint8_t>((b + n / 2) / n)};
            }
        }
        if (short_read) {
            fail(error, path, std::ftell(f), "file ends inside the raster");
            break;
        }
        ok = true;
    } while (false);
    std::fclose(f);
    return ok;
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
