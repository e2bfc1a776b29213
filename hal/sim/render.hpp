// Ray-cast renderer of the simulated field for one camera model. Along an image row the rays'
// directions are linear in the column (a pinhole row is a plane through the lens), so a row
// costs a few per-row constants and then four rays at a time in vector registers (sixteen
// with AVX-512, chosen at run time); nothing is allocated per frame. render.cpp: set-up and the
// frame; render_row.cpp: the four-lane row caster; render_avx512.cpp: its sixteen-lane twin.
#pragma once
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "hal/sim/config.hpp"
#include "hal/sim/world.hpp"
#include "vision/image.hpp"

#if defined(__aarch64__)
#include <arm_neon.h>
#endif

namespace hal::sim {

// Ground truth per capture pixel: vision::kBall / kGoal / kLine bits (0 = none of them).
using LabelImage = vision::Image<std::uint8_t, vision::kCaptureWidth, vision::kCaptureHeight>;
constexpr int kCapturePixels = vision::kCaptureWidth * vision::kCaptureHeight;

// Linear light per pixel and channel, before gain, vignetting, gamma and noise.
struct Radiance {
    std::vector<float> r, g, b;   // kCapturePixels each, sized once
    Radiance() : r(kCapturePixels), g(kCapturePixels), b(kCapturePixels) {}
};

// Four-lane vectors (GCC/Clang vector extensions: SSE2 on x86-64, NEON on ARM, plain code
// elsewhere), shared by the renderer and the camera's sensor chain.
namespace vec {
typedef float f4 __attribute__((vector_size(16)));
typedef int i4 __attribute__((vector_size(16)));
inline f4 load(const float* p) {
    f4 x;
    std::memcpy(&x, p, sizeof x);
    return x;
}
template <class V, class T> inline void store(T* p, V x) { std::memcpy(p, &x, sizeof x); }
// Masks are lanes of all ones (true) or zeros, as vector comparisons give.
inline f4 sel(i4 m, f4 a, f4 b) {
    return reinterpret_cast<f4>((m & reinterpret_cast<i4>(a)) | (~m & reinterpret_cast<i4>(b)));
}
inline i4 sel(i4 m, i4 a, i4 b) { return (m & a) | (~m & b); }
#if defined(__SSE2__)
inline bool any(i4 m) { return __builtin_ia32_movmskps(reinterpret_cast<f4>(m)) != 0; }
inline bool all(i4 m) { return __builtin_ia32_movmskps(reinterpret_cast<f4>(m)) == 15; }
inline f4 vmin(f4 a, f4 b) { return __builtin_ia32_minps(a, b); }
inline f4 vmax(f4 a, f4 b) { return __builtin_ia32_maxps(a, b); }
#else
inline bool any(i4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
inline bool all(i4 m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
inline f4 vmin(f4 a, f4 b) { return a < b ? a : b; }
inline f4 vmax(f4 a, f4 b) { return a > b ? a : b; }
#endif
inline f4 vabs(f4 a) { return reinterpret_cast<f4>(reinterpret_cast<i4>(a) & 0x7fffffff); }
// Table look-up per lane; the indices go through memory, which is cheaper than extracting
// lanes from a register on SSE2.
inline f4 gather(const float* t, i4 i) {
    // Indices two at a time out of the register (64-bit lane moves, a shift each): cheaper than
    // four 32-bit lane extractions, and than a store read back as four words, which stalls on
    // store forwarding.
    typedef long long i2 __attribute__((vector_size(16)));
    i2 q;
    std::memcpy(&q, &i, sizeof q);
    const long long a = q[0], b = q[1];
    return f4{t[static_cast<std::int32_t>(a)], t[static_cast<std::int32_t>(a >> 32)],
              t[static_cast<std::int32_t>(b)], t[static_cast<std::int32_t>(b >> 32)]};
}
// Correctly rounded square root (IEEE), so every target gives the same bits.
inline f4 vsqrt(f4 x) {
#if defined(__SSE2__)
    return __builtin_ia32_sqrtps(x);
#elif defined(__aarch64__)
    return (f4)vsqrtq_f32((float32x4_t)x);
#else
    return f4{__builtin_sqrtf(x[0]), __builtin_sqrtf(x[1]), __builtin_sqrtf(x[2]), __builtin_sqrtf(x[3])};
#endif
}
}  // namespace vec

class Renderer {
public:
    Renderer(const WorldConfig& world, const CameraSimConfig& cam);

    // What one instant costs to set up once: lens, heading, the ball's pixel box and light.
    struct Plan {
        float Lx, Ly, c, sn;        // lens on the field; heading cos / sin
        float ddx, ddy;             // world ray direction step per grid column
        int bu0, bu1, bv0, bv1;     // grid pixels the ball can cover (empty when bu1 < bu0)
        float Cx, Cy;               // ball centre on the floor plane
        float ocx, ocy, ocz, cq;    // lens -> ball centre; |oc|^2 - r^2
        float ldx, ldy, ldz;        // unit direction toward the lamps, seen from the ball
    };
    Plan plan(const SceneState& s) const;
    // Linear radiance of grid row v (grid_width() values per channel) and its labels
    // (grid_width() bytes; lab may be null: then no labels are made, the radiance is the same). If e and m are not null, every pixel not on the ball also gets its
    // light e[u] and material m[u] (kMat*), with r, g, b = albedo(m) x e exactly; returns which
    // groups of 8 pixels (bit k: pixels 8k..8k+7) have no ball pixel (0 without e and m).
    std::uint32_t render_row(const Plan& p, int v, float* r, float* g, float* b, std::uint8_t* lab,
                             float* e = nullptr, std::int32_t* m = nullptr) const;
    enum : int { kMatFloor = 0, kMatWall, kMatBand, kMatGoal, kMatSky, kMaterials };
    // Linear albedo of material k (sky: the sky colour; its light is 0.8).
    const float* albedo(int k) const { return mat_alb_[k]; }
    // Largest light any material can have (the floor map's brightest cell, or the sky's 0.8).
    float light_max() const { return std::max(floor_light_max_, 0.8f); }

    // Renders the instant s into grid_width() x grid_height() radiance values (the capture size,
    // or half of it with render_scale 2); labels (full capture size) may be null.
    void render(const SceneState& s, Radiance& out, LabelImage* labels) const;

    // Whether render_row() takes the 16-lane AVX-512 path where it can (rows with light and
    // material handed over, with or without labels). On by default when the CPU has AVX-512 F/BW/DQ/VL;
    // tests turn it off to compare (both paths give the same floats). Asking for it on a CPU
    // without it leaves it off.
    void use_avx512(bool on);
    bool avx512() const { return avx512_; }
    static bool cpu_has_avx512();

    // Continuous pixel coordinates (pixel (u, v) spans [u, u+1) x [v, v+1)) of a field point;
    // false when it is behind the lens.
    bool project(const SceneState& s, double x_cm, double y_cm, double z_cm, double& u,
                 double& v) const;
    double focal_px() const { return f_; }
    int scale() const { return scale_; }
    int grid_width() const { return vision::kCaptureWidth / scale_; }
    int grid_height() const { return vision::kCaptureHeight / scale_; }

private:
    static constexpr float kFar = 1e9f;     // ray parameter of "nothing hit"
    static constexpr float kMapCell = 2.0f;  // cm, the floor light map's cell
    // Per-row scalars both row paths start from.
    struct RowSetup {
        float dx0, dy0, dz;         // field-frame ray direction of column 0 (plus u (ddx, ddy, 0))
        float tf;                   // ray parameter of the floor (kFar when the row sees none)
        float fx0, fy0, fdx, fdy;   // floor point of column 0 and its step per column
        bool has_floor, row_inside, shadow_row, ball_row;
    };
    RowSetup setup_row(const Plan& p, int v) const;
    std::uint32_t row_avx512(const Plan& p, int v, float* r, float* g, float* b, std::uint8_t* lab,
                             float* e, std::int32_t* m) const;
    template <bool kLabels>
    std::uint32_t row_impl(const Plan& p, int v, float* r, float* g, float* b, std::uint8_t* lab,
                           float* e, std::int32_t* m) const;
    void lens_world(const SceneState& s, float& lx, float& ly) const;
    // Field point -> camera coordinates (X right, Y down, Z forward), cm.
    void to_camera(const SceneState& s, double x, double y, double z, double& X, double& Y,
                   double& Z) const;
    WorldConfig w_;
    CameraSimConfig cam_;
    double f_ = 0, cx_ = 0, cy_ = 0;
    int scale_ = 1;
    // Per grid row, robot frame: the (unnormalised) ray direction of column 0, (x, y, z) with
    // a forward component of 1 in the camera; columns add (step_x_, step_y_, 0) each.
    std::vector<float> row_x_, row_y_, row_z_;
    float step_x_ = 0, step_y_ = 0;
    // Floor light times carpet texture on a 2 cm grid (field plus goal box), padded at the end
    // so an index rounded up at the last cell stays inside.
    std::vector<float> floor_light_;
    int map_nx_ = 0, map_ny_ = 0;
    float floor_light_max_ = 0;
    float floor_alb_[3], wall_alb_[3], line_alb_[3], goal_alb_[3], ball_alb_[3], sky_alb_[3];
    float mat_alb_[kMaterials][3];
    bool avx512_ = false;
};

// Each label of a half-size row twice, into a full-size row (render_scale 2).
void double_labels(const std::uint8_t* half, int half_width, std::uint8_t* full);

// sRGB 0-255 <-> linear 0-1.
float srgb_to_linear(std::uint8_t v);

}  // namespace hal::sim
