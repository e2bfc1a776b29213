// The simulated camera's sensor chain in plain C++, one lane at a time: the same integers as the
// SSE2 rows (sim_sensor.cpp), for targets without SSE2 and the test that the two agree.
#include <algorithm>

#include "hal/sim/sensor_chain.hpp"
#include "hal/sim/sim_camera.hpp"

namespace hal::sim {
using namespace sensor;
namespace {

using vec::f4;
using vec::i4;

// Scalar models of the 16-bit lane operations, for the portable path.
inline int sat16(int x) { return x < -32768 ? -32768 : x > 32767 ? 32767 : x; }
inline int mulhs(int a, int k) { return (a * k) >> 16; }  // pmulhw (arithmetic shift = floor)
inline int mulhu(int a, int k) {                           // pmulhuw
    return static_cast<int>((static_cast<std::uint32_t>(a & 0xFFFF) * static_cast<std::uint32_t>(k)) >> 16);
}
inline int avg_up(int a, int b) { return (a + b + 1) >> 1; }  // pavgw on offset-binary lanes
inline std::uint8_t to_dn8(int q) {  // packus((q + 2^(kQ-1)) >> kQ)
    const int x = sat16(q + (1 << (kQ - 1))) >> kQ;
    return static_cast<std::uint8_t>(x < 0 ? 0 : x > 255 ? 255 : x);
}

}  // namespace

// The same integers as sensor_row(), one lane at a time (targets without SSE2, and the test
// that the two agree).
void SimCamera::sensor_row_portable(const float* R, const float* G, const float* B, int v,
                                    const Exposure& x, CameraFrame& out, MaterialRow fr) const {
    const int GW = renderer_.grid_width(), S = renderer_.scale();
    const int base = v * GW, P = GW * renderer_.grid_height();
    const float* const vig = vignette_.data() + base;
    const NoiseTables& nt = noise_tables();
    const std::int16_t* const n1 = nt.t[0] + x.noise_at[0] + base;
    const std::int16_t* const n2 = nt.t[1] + x.noise_at[1] + base;
    const float* const rad[3] = {R, G, B};
    alignas(16) std::int16_t q[3][vision::kCaptureWidth];
    for (int u = 0; u < GW; u += 4) {
        const f4 gv = x.gain * vec::load(vig + u);
        // Groups of eight without a ball pixel take the material tables, as in the vector path.
        const bool table = (fr.groups >> (u / 8)) & 1;
        const i4 fidx = table ? mat_index(fr.e + u, fr.m + u, x.mat_gain * vec::load(vig + u)) : i4{};
        for (int c = 0; c < 3; ++c) {
            const i4 idx = level_index(rad[c] + u, gv);
            for (int k = 0; k < 4; ++k) {
                const std::int32_t t = table ? mat_lut_[4 * fidx[k] + c] : level_lut_[idx[k]];
                const int w = static_cast<std::int16_t>(n1[c * P + u + k] + n2[c * P + u + k]);
                const int d = (t & 0xFFFF) * (1 << (kMaddBits - kLutDnBits)) + (t >> 16) * w;
                const int qq = sat16((d + (1 << (kMaddBits - kQ - 1))) >> (kMaddBits - kQ));
                q[c][u + k] = static_cast<std::int16_t>(std::min(std::max(qq, kQLo), kQHi));
            }
        }
    }
    std::uint8_t px[3][vision::kCaptureWidth];
    if (!cfg_.yuyv_chroma) {
        for (int c = 0; c < 3; ++c)
            for (int u = 0; u < GW; ++u) px[c][u] = to_dn8(q[c][u]);
    } else {
        std::int16_t y[vision::kCaptureWidth], cb[vision::kCaptureWidth / 2 + 1], cr[vision::kCaptureWidth / 2 + 1];
        for (int u = 0; u < GW; ++u) {
            const int s = static_cast<std::int16_t>(mulhu(q[0][u] + kYBias, kYr) + mulhu(q[1][u] + kYBias, kYg) +
                                                    mulhu(q[2][u] + kYBias, kYb));
            y[u] = static_cast<std::int16_t>(s - kYBias + 1);
        }
        const int J = GW / 2;
        for (int j = 0; j < J; ++j) {
            const int u = 2 * j;
            const int sb = (q[2][u] - y[u]) * kCb + (q[2][u + 1] - y[u + 1]) * kCb;
            const int sr = (q[0][u] - y[u]) * kCr + (q[0][u + 1] - y[u + 1]) * kCr;
            cb[j] = static_cast<std::int16_t>(sat16((sb + (1 << 14)) >> 15));
            cr[j] = static_cast<std::int16_t>(sat16((sr + (1 << 14)) >> 15));
        }
        cb[J] = cb[J - 1];
        cr[J] = cr[J - 1];
        for (int u = 0; u < GW; ++u) {
            const int j = u / 2;
            const int b = u % 2 == 0 ? cb[j] : avg_up(cb[j], cb[j + 1]);
            const int r = u % 2 == 0 ? cr[j] : avg_up(cr[j], cr[j + 1]);
            const int yy = y[u];
            px[0][u] = to_dn8(sat16(yy + sat16(r + mulhs(r, kRcr))));
            px[1][u] = to_dn8(sat16(sat16(yy - mulhs(b, kGcb)) - static_cast<std::int16_t>(r - mulhs(r, kGcr))));
            px[2][u] = to_dn8(sat16(yy + sat16(sat16(b + b) - mulhs(b, kBcb))));
        }
    }
    for (int vv = S * v; vv < S * (v + 1); ++vv) {
        vision::Rgb8* row = out.image.row(vv);
        for (int u = 0; u < GW; ++u)
            for (int k = 0; k < S; ++k) row[S * u + k] = vision::Rgb8{px[0][u], px[1][u], px[2][u]};
    }
}

}  // namespace hal::sim
