// Image types with a compile-time capacity and a runtime size; rows are addressed by stride.
#pragma once
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace vision {

struct Rgb8 {
    std::uint8_t r, g, b;
};

// Capacity MaxW x MaxH pixels lives inside the object (no heap). width/height <= capacity;
// stride is in pixels and equals MaxW, so any size up to the capacity fits without reallocation.
template <class Px, int MaxW, int MaxH>
struct Image {
    static constexpr int kMaxWidth = MaxW;
    static constexpr int kMaxHeight = MaxH;
    static constexpr int kStride = MaxW;

    int width = 0;
    int height = 0;
    Px px[static_cast<std::size_t>(MaxW) * MaxH];

    // false (and unchanged) when w x h does not fit the capacity.
    bool set_size(int w, int h) {
        if (w < 0 || h < 0 || w > MaxW || h > MaxH) return false;
        width = w;
        height = h;
        return true;
    }
    Px* row(int y) { return px + static_cast<std::ptrdiff_t>(y) * kStride; }
    const Px* row(int y) const { return px + static_cast<std::ptrdiff_t>(y) * kStride; }
    Px& at(int x, int y) { return row(y)[x]; }
    const Px& at(int x, int y) const { return row(y)[x]; }
};

// A non-owning window on pixels: what the stages take, so one stage serves every capacity.
template <class Px>
struct View {
    Px* data = nullptr;
    int width = 0;
    int height = 0;
    int stride = 0;  // pixels from one row to the next

    Px* row(int y) const { return data + static_cast<std::ptrdiff_t>(y) * stride; }
    Px& at(int x, int y) const { return row(y)[x]; }

    // A writable view is also a read-only one.
    template <class Q = Px, std::enable_if_t<!std::is_const_v<Q>, int> = 0>
    operator View<const Q>() const {
        return View<const Q>{data, width, height, stride};
    }
};

template <class Px, int W, int H>
View<Px> view(Image<Px, W, H>& im) {
    return View<Px>{im.px, im.width, im.height, Image<Px, W, H>::kStride};
}
template <class Px, int W, int H>
View<const Px> view(const Image<Px, W, H>& im) {
    return View<const Px>{im.px, im.width, im.height, Image<Px, W, H>::kStride};
}

constexpr int kCaptureWidth = 160;  // what the camera delivers
constexpr int kCaptureHeight = 120;
constexpr int kWorkWidth = 80;      // what vision works on after the 2x2 resize
constexpr int kWorkHeight = 60;

using CaptureImage = Image<Rgb8, kCaptureWidth, kCaptureHeight>;

}  // namespace vision
