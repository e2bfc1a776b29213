// Ray casting of floor, walls with the purple band, the goal box and the shaded ball, four
// rays at a time with selects instead of branches (sixteen on a CPU with AVX-512: the same
// operations, see row_avx512 at the end).
#include "hal/sim/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "vision/classifier.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>  // AVX-512 row path, used only behind a run-time check
#endif

namespace hal::sim {
namespace {

using vec::f4;
using vec::i4;

constexpr float kFar = 1e9f;
constexpr double kDeg = M_PI / 180.0;
constexpr float kMapCell = 2.0f;  // cm
static_assert(vision::kCaptureWidth % 8 == 0, "rows are processed 4 pixels at a time, at scale 1 and 2");

// Cheap repeatable hash texture in [-1, 1].
float hash_noise(int x, int y) {
    std::uint32_t h = static_cast<std::uint32_t>(x) * 374761393u + static_cast<std::uint32_t>(y) * 668265263u;
    h = (h ^ (h >> 13)) * 1274126177u;
    h ^= h >> 16;
    return static_cast<float>(h & 0xFFFF) / 32767.5f - 1.0f;
}

f4 splat(float x) { return f4{} + x; }
using vec::sel;

// A label bit placed in byte k of lane k (little-endian), so four lanes OR into four bytes.
i4 at_lanes(unsigned bit) {
    const int b = static_cast<int>(bit);
    return i4{b, b << 8, b << 16, b << 24};
}
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "labels are packed by byte order");
static_assert(vision::kBall < 128 && vision::kGoal < 128 && vision::kLine < 128, "bytes stay positive");

}  // namespace

float srgb_to_linear(std::uint8_t v) {
    const float c = v / 255.0f;
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

Renderer::Renderer(const WorldConfig& world, const CameraSimConfig& cam) : w_(world), cam_(cam) {
    const vision::CameraModel& m = cam.model;
    const int W = m.width_px, H = m.height_px;
    if (W != vision::kCaptureWidth || H != vision::kCaptureHeight)
        throw std::invalid_argument("sim: camera.model must be 160 x 120 (the capture size)");
    f_ = (W / 2.0) / std::tan(m.hfov_deg * kDeg / 2);
    cx_ = W / 2.0;
    cy_ = H / 2.0;
    const double ct = std::cos(m.tilt_deg * kDeg), st = std::sin(m.tilt_deg * kDeg);
    const double cp = std::cos(m.pan_deg * kDeg), sp = std::sin(m.pan_deg * kDeg);
    scale_ = cam.render_scale;
    avx512_ = cpu_has_avx512();
    const double half = scale_ / 2.0;  // ray through the centre of each grid cell
    // Camera ray (forward 1, left L, up U) -> robot frame; L falls by scale / f per column.
    const int GH = H / scale_;
    row_x_.resize(GH);
    row_y_.resize(GH);
    row_z_.resize(GH);
    const double L0 = -(half - cx_) / f_, dL = -scale_ / f_;
    for (int v = 0; v < GH; ++v) {
        const double U = -(v * scale_ + half - cy_) / f_;
        const double x = ct - st * U, z = st + ct * U;
        row_x_[v] = static_cast<float>(cp * x - sp * L0);
        row_y_[v] = static_cast<float>(sp * x + cp * L0);
        row_z_[v] = static_cast<float>(z);
    }
    step_x_ = static_cast<float>(-sp * dL);
    step_y_ = static_cast<float>(cp * dL);

    const SceneLook& look = cam.look;
    for (int c = 0; c < 3; ++c) {
        floor_alb_[c] = srgb_to_linear(look.floor_rgb[c]);
        wall_alb_[c] = srgb_to_linear(look.wall_rgb[c]);
        line_alb_[c] = srgb_to_linear(look.line_rgb[c]);
        goal_alb_[c] = srgb_to_linear(look.goal_rgb[c]);
        ball_alb_[c] = srgb_to_linear(look.ball_rgb[c]);
        sky_alb_[c] = srgb_to_linear(look.sky_rgb[c]);
        mat_alb_[kMatFloor][c] = floor_alb_[c];
        mat_alb_[kMatWall][c] = wall_alb_[c];
        mat_alb_[kMatBand][c] = line_alb_[c];
        mat_alb_[kMatGoal][c] = goal_alb_[c];
        mat_alb_[kMatSky][c] = sky_alb_[c];
    }

    // Floor light: four overhead lamps (cosine / distance^2), darker where walls shade it,
    // times a faint carpet mottle.
    const FieldConfig& fc = world.field;
    const double X = fc.length_cm / 2, Y = fc.width_cm / 2;
    map_nx_ = static_cast<int>(std::ceil((fc.length_cm + fc.goal_depth_cm) / kMapCell)) + 1;
    map_ny_ = static_cast<int>(std::ceil(fc.width_cm / kMapCell)) + 1;
    floor_light_.assign(static_cast<std::size_t>(map_nx_) * map_ny_ + 8, 1.0f);
    const double Hl = look.light_height_cm;
    auto direct = [&](double x, double y) {
        double e = 0;
        for (double lx : {-X / 2, X / 2})
            for (double ly : {-Y / 2, Y / 2}) {
                const double d2 = (x - lx) * (x - lx) + (y - ly) * (y - ly) + Hl * Hl;
                e += Hl / (d2 * std::sqrt(d2));
            }
        return e;
    };
    const double e0 = direct(0, 0);
    for (int j = 0; j < map_ny_; ++j) {
        for (int i = 0; i < map_nx_; ++i) {
            const double x = -X + (i + 0.5) * kMapCell, y = -Y + (j + 0.5) * kMapCell;
            double d_wall = std::min({X + x, Y - y, Y + y});
            if (x <= X) d_wall = std::min(d_wall, X - x);
            else d_wall = std::min({X + fc.goal_depth_cm - x, fc.goal_width_cm / 2 - std::fabs(y)});
            const double occl = 1.0 - 0.35 * std::exp(-std::max(0.0, d_wall) / 6.0);
            double e = look.ambient + (1.0 - look.ambient) * direct(x, y) / e0;
            if (x > X) e *= 0.6;  // inside the goal box
            const double tex = 1.0 + look.floor_texture * (0.7 * hash_noise(i, j) +
                                                           0.3 * hash_noise(i / 4 + 1000, j / 4));
            floor_light_[static_cast<std::size_t>(j) * map_nx_ + i] = static_cast<float>(e * occl * tex);
            floor_light_max_ = std::max(floor_light_max_, static_cast<float>(e * occl * tex));
        }
    }
}

void Renderer::lens_world(const SceneState& s, float& lx, float& ly) const {
    const double c = std::cos(s.robot.theta_rad), sn = std::sin(s.robot.theta_rad);
    const double mx = cam_.model.mount_x_cm, my = cam_.model.mount_y_cm;
    lx = static_cast<float>(s.robot.x_cm + c * mx - sn * my);
    ly = static_cast<float>(s.robot.y_cm + sn * mx + c * my);
}

void Renderer::to_camera(const SceneState& s, double x, double y, double z, double& X, double& Y,
                         double& Z) const {
    const vision::CameraModel& m = cam_.model;
    const double c = std::cos(s.robot.theta_rad), sn = std::sin(s.robot.theta_rad);
    const double dx = x - s.robot.x_cm, dy = y - s.robot.y_cm;
    const double rx = c * dx + sn * dy - m.mount_x_cm, ry = -sn * dx + c * dy - m.mount_y_cm;
    const double rz = z - m.mount_height_cm;
    const double cp = std::cos(m.pan_deg * kDeg), sp = std::sin(m.pan_deg * kDeg);
    const double px = cp * rx + sp * ry, py = -sp * rx + cp * ry;
    const double ct = std::cos(m.tilt_deg * kDeg), st = std::sin(m.tilt_deg * kDeg);
    Z = ct * px + st * rz;    // forward
    X = -py;                  // right
    Y = -(-st * px + ct * rz);  // down
}

bool Renderer::project(const SceneState& s, double x, double y, double z, double& u,
                       double& v) const {
    double X, Y, Z;  // right, down, forward
    to_camera(s, x, y, z, X, Y, Z);
    if (Z <= 1e-6) return false;
    u = cx_ + f_ * X / Z;
    v = cy_ + f_ * Y / Z;
    return true;
}

Renderer::Plan Renderer::plan(const SceneState& s) const {
    const SceneLook& look = cam_.look;
    const int W = grid_width(), H = grid_height(), S = scale_;
    const double X = w_.field.length_cm / 2, Y = w_.field.width_cm / 2;
    Plan p;
    p.c = static_cast<float>(std::cos(s.robot.theta_rad));
    p.sn = static_cast<float>(std::sin(s.robot.theta_rad));
    lens_world(s, p.Lx, p.Ly);
    p.ddx = p.c * step_x_ - p.sn * step_y_;
    p.ddy = p.sn * step_x_ + p.c * step_y_;

    // Ball: centre, light direction toward the lamps, and the pixels it can cover.
    const float r = static_cast<float>(w_.ball.radius_cm), h = cam_.model.mount_height_cm;
    p.Cx = static_cast<float>(s.ball_x_cm);
    p.Cy = static_cast<float>(s.ball_y_cm);
    p.ocx = p.Cx - p.Lx;
    p.ocy = p.Cy - p.Ly;
    p.ocz = r - h;
    p.cq = p.ocx * p.ocx + p.ocy * p.ocy + p.ocz * p.ocz - r * r;
    p.bu0 = p.bv0 = 0;
    p.bu1 = p.bv1 = -1;
    if (p.cq <= 0) {
        p.bu1 = W - 1;
        p.bv1 = H - 1;
    } else {
        // Exact extent of the sphere's outline: the image lines u = const whose planes through
        // the lens touch the sphere solve (Z^2 - r^2) w^2 - 2 f X Z w + f^2 (X^2 - r^2) = 0,
        // w = u - cx (camera X right, Y down, Z forward); likewise for v with Y.
        double umin = 0, umax = 0, vmin = 0, vmax = 0;
        double cxc, cyc, czc;
        to_camera(s, p.Cx, p.Cy, r, cxc, cyc, czc);
        const double rr = static_cast<double>(r) * r;
        const double A = czc * czc - rr;
        bool all = A > 1e-6 && czc > 0;
        auto extent = [&](double q, double c0, double& lo, double& hi) {
            const double Bq = -2 * f_ * q * czc, Cq = f_ * f_ * (q * q - rr);
            const double disc = Bq * Bq - 4 * A * Cq;
            if (disc < 0) return false;
            const double sq = std::sqrt(disc);
            lo = c0 + (-Bq - sq) / (2 * A);
            hi = c0 + (-Bq + sq) / (2 * A);
            return true;
        };
        if (all) all = extent(cxc, cx_, umin, umax) && extent(cyc, cy_, vmin, vmax);
        if (czc <= -static_cast<double>(r)) {
            // Wholly behind the lens plane: not in view (the box stays empty).
        } else if (!all) {
            // The sphere reaches behind the lens plane: test the whole frame.
            p.bu1 = W - 1;
            p.bv1 = H - 1;
        } else if (umax >= 0 && umin < W * S && vmax >= 0 && vmin < H * S) {
            p.bu0 = std::max(0, static_cast<int>(std::floor(umin / S)) - 1);
            p.bu1 = std::min(W - 1, static_cast<int>(std::floor(umax / S)) + 1);
            p.bv0 = std::max(0, static_cast<int>(std::floor(vmin / S)) - 1);
            p.bv1 = std::min(H - 1, static_cast<int>(std::floor(vmax / S)) + 1);
        }
    }
    double ldx = 0, ldy = 0, ldz = 0;
    const double Hl = look.light_height_cm;
    for (double lx : {-X / 2.0, X / 2.0})
        for (double ly : {-Y / 2.0, Y / 2.0}) {
            const double dx = lx - p.Cx, dy = ly - p.Cy, dz = Hl - r;
            const double d2 = dx * dx + dy * dy + dz * dz;
            const double wgt = 1.0 / (d2 * std::sqrt(d2));
            ldx += dx * wgt;
            ldy += dy * wgt;
            ldz += dz * wgt;
        }
    const double n = std::sqrt(ldx * ldx + ldy * ldy + ldz * ldz);
    p.ldx = static_cast<float>(ldx / n);
    p.ldy = static_cast<float>(ldy / n);
    p.ldz = static_cast<float>(ldz / n);
    return p;
}

// Per-row scalars, shared by the 4-lane and the 16-lane row code (so both see the same floats).
Renderer::RowSetup Renderer::setup_row(const Plan& p, int v) const {
    const FieldConfig& fc = w_.field;
    const int W = grid_width();
    const float X = static_cast<float>(fc.length_cm / 2), Y = static_cast<float>(fc.width_cm / 2);
    const float h = cam_.model.mount_height_cm;
    const float r = static_cast<float>(w_.ball.radius_cm);
    const float shadow_r2 = (1.15f * r) * (1.15f * r);
    RowSetup rs;
    // This row's rays in the field frame: direction (dx0 + u ddx, dy0 + u ddy, dz).
    const float rx = row_x_[v], ry = row_y_[v], dz = row_z_[v];
    rs.dz = dz;
    rs.dx0 = p.c * rx - p.sn * ry;
    rs.dy0 = p.sn * rx + p.c * ry;
    const float dx0 = rs.dx0, dy0 = rs.dy0;
    // The floor points of a row lie on a line: P(u) = P0 + u dP (t = -h / dz on every ray).
    const bool has_floor = dz < 0;
    const float tf = has_floor ? -h / dz : kFar;
    const float fx0 = has_floor ? p.Lx + tf * dx0 : 0.0f, fy0 = has_floor ? p.Ly + tf * dy0 : 0.0f;
    const float fdx = has_floor ? tf * p.ddx : 0.0f, fdy = has_floor ? tf * p.ddy : 0.0f;
    const float fxe = fx0 + (W - 1) * fdx, fye = fy0 + (W - 1) * fdy;
    // The field is convex: both ends inside -> the whole row sees the field floor (or the ball).
    rs.row_inside = has_floor && std::fabs(fx0) <= X && std::fabs(fy0) <= Y &&
                    std::fabs(fxe) <= X && std::fabs(fye) <= Y;
    rs.shadow_row = false;
    if (has_floor) {
        // Nearest point of the row's floor segment to the ball: is any of it in the shadow?
        const float qx = p.Cx - fx0, qy = p.Cy - fy0, dd = fdx * fdx + fdy * fdy;
        float us = dd > 0 ? (qx * fdx + qy * fdy) / dd : 0.0f;
        us = std::min(std::max(us, 0.0f), static_cast<float>(W - 1));
        const float ex = fx0 + us * fdx - p.Cx, ey = fy0 + us * fdy - p.Cy;
        rs.shadow_row = ex * ex + ey * ey < shadow_r2 * 1.01f + 0.01f;
    }
    rs.has_floor = has_floor;
    rs.tf = tf;
    rs.fx0 = fx0;
    rs.fy0 = fy0;
    rs.fdx = fdx;
    rs.fdy = fdy;
    rs.ball_row = v >= p.bv0 && v <= p.bv1 && p.bu1 >= p.bu0;
    return rs;
}

bool Renderer::cpu_has_avx512() {
#if defined(__x86_64__) && defined(__GNUC__)
    static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                            __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
    return yes;
#else
    return false;
#endif
}

void Renderer::use_avx512(bool on) { avx512_ = on && cpu_has_avx512(); }

std::uint32_t Renderer::render_row(const Plan& p, int v, float* R, float* Gc, float* B,
                                   std::uint8_t* lab_out, float* E, std::int32_t* M) const {
#if defined(__x86_64__) && defined(__GNUC__)
    if (avx512_ && E && M) return row_avx512(p, v, R, Gc, B, lab_out, E, M);
#endif
    return lab_out ? row_impl<true>(p, v, R, Gc, B, lab_out, E, M)
                   : row_impl<false>(p, v, R, Gc, B, nullptr, E, M);
}

// kLabels false: no label bytes are formed or stored (lab_out is null), the rest is the same.
template <bool kLabels>
std::uint32_t Renderer::row_impl(const Plan& p, int v, float* R, float* Gc, float* B,
                                 std::uint8_t* lab_out, float* E, std::int32_t* M) const {
    static_assert(vision::kCaptureWidth / 8 <= 32, "one bit per group of 8 in a 32-bit mask");
    if (!M) E = nullptr;
    const FieldConfig& fc = w_.field;
    const int W = grid_width();
    const float X = static_cast<float>(fc.length_cm / 2), Y = static_cast<float>(fc.width_cm / 2);
    const float G = static_cast<float>(fc.goal_width_cm / 2);
    const float D = static_cast<float>(fc.goal_depth_cm);
    const float gh = static_cast<float>(fc.goal_height_cm), wh = static_cast<float>(fc.wall_height_cm);
    const float line_lo = static_cast<float>(fc.line_center_cm - fc.line_width_cm / 2);
    const float line_hi = static_cast<float>(fc.line_center_cm + fc.line_width_cm / 2);
    const float h = cam_.model.mount_height_cm;
    const float r = static_cast<float>(w_.ball.radius_cm);
    const float inv_cell = 1.0f / kMapCell;
    const float mnx = static_cast<float>(map_nx_);
    const float* const fl = floor_light_.data();
    const float shadow_r2 = (1.15f * r) * (1.15f * r), inv_shadow_r2 = 1.0f / shadow_r2;

    const RowSetup rs = setup_row(p, v);
    const float dx0 = rs.dx0, dy0 = rs.dy0, dz = rs.dz, tf = rs.tf;
    const float fx0 = rs.fx0, fy0 = rs.fy0, fdx = rs.fdx, fdy = rs.fdy;
    const bool has_floor = rs.has_floor, row_inside = rs.row_inside, shadow_row = rs.shadow_row;
    const bool ball_row = rs.ball_row;

    // Local copies: stores through R/Gc/B could otherwise alias the members.
    // Broadcast once: with every register taken, GCC then reads a vector operand from the
    // stack instead of broadcasting a spilled scalar again in each iteration.
    const f4 fa[3] = {splat(floor_alb_[0]), splat(floor_alb_[1]), splat(floor_alb_[2])};
    const f4 wa[3] = {splat(wall_alb_[0]), splat(wall_alb_[1]), splat(wall_alb_[2])};
    const f4 la[3] = {splat(line_alb_[0]), splat(line_alb_[1]), splat(line_alb_[2])};
    const f4 ga[3] = {splat(goal_alb_[0]), splat(goal_alb_[1]), splat(goal_alb_[2])};
    const f4 ba[3] = {splat(ball_alb_[0]), splat(ball_alb_[1]), splat(ball_alb_[2])};
    const f4 sr = splat(sky_alb_[0] * 0.8f), sg = splat(sky_alb_[1] * 0.8f), sb = splat(sky_alb_[2] * 0.8f);
    const float amb = static_cast<float>(cam_.look.ambient);
    const bool highlight = cam_.look.ball_highlight;
    const float inv_r = 1.0f / r;
    // Map coordinates (cells) of the row's floor points are linear in u too.
    const float mx0 = (fx0 + X) * inv_cell, mdx = fdx * inv_cell;
    const float my0 = (fy0 + Y) * inv_cell, mdy = fdy * inv_cell;

    const f4 vmnx = splat(mnx), vCx = splat(p.Cx), vCy = splat(p.Cy), vks = splat(0.55f * inv_shadow_r2);
    // Floor light at map coordinates (mx, my) >= 0, times the ball's soft shadow at (fx, fy).
    auto floor_e = [&](f4 mx, f4 my, f4 fx, f4 fy, bool shadow) __attribute__((always_inline)) {
        const f4 myi = __builtin_convertvector(__builtin_convertvector(my, i4), f4);
        const i4 idx = __builtin_convertvector(myi * vmnx + mx, i4);
        f4 e = vec::gather(fl, idx);
        if (shadow) {
            const f4 dx = fx - vCx, dy = fy - vCy;
            e *= vec::vmin(splat(1.0f), 0.45f + vks * (dx * dx + dy * dy));
        }
        return e;
    };

    const f4 lane = {0.0f, 1.0f, 2.0f, 3.0f};
    // With light and material handed over, r, g, b are needed only in the groups of 8 the ball
    // box touches (the sensor takes the per-channel path there).
    const int rgb_lo = !E ? 0 : ball_row ? (p.bu0 & ~7) : W;
    const int rgb_hi = !E ? W : ball_row ? (p.bu1 | 7) : -1;
    // Per lane: the distance parameter of the surface hit, for the ball's depth test.
    alignas(16) float t_row[vision::kCaptureWidth];
    if (row_inside) {
        // Most rows: field floor only, no labels.
        if (kLabels) std::memset(lab_out, 0, static_cast<std::size_t>(W));
        // Four floor pixels' light: to the sensor's material table, and as RGB near the ball.
        auto put_floor = [&](int u0, f4 e) __attribute__((always_inline)) {
            if (E) {
                vec::store(E + u0, e);
                vec::store(M + u0, i4{});
            }
            if (u0 + 3 >= rgb_lo && u0 <= rgb_hi) {
                vec::store(R + u0, fa[0] * e);
                vec::store(Gc + u0, fa[1] * e);
                vec::store(B + u0, fa[2] * e);
            }
        };
        if (!shadow_row) {
            f4 mx = mx0 + lane * mdx, my = my0 + lane * mdy;
            const f4 step_m = splat(4 * mdx), step_n = splat(4 * mdy);
            for (int u0 = 0; u0 < W; u0 += 4, mx += step_m, my += step_n) {
                const f4 e = floor_e(mx, my, mx, my, false);
                put_floor(u0, e);
            }
        } else {
            for (int u0 = 0; u0 < W; u0 += 4) {
                const f4 uf = static_cast<float>(u0) + lane;
                const f4 e = floor_e(mx0 + uf * mdx, my0 + uf * mdy, fx0 + uf * fdx, fy0 + uf * fdy, true);
                put_floor(u0, e);
            }
        }
    } else {
        const f4 wx_pos = splat(X - p.Lx), wx_neg = splat(-X - p.Lx);
        const f4 vX = splat(X), vY = splat(Y), vnX = splat(-X), vnY = splat(-Y), vcell = splat(inv_cell);
        const f4 vfx0 = splat(fx0), vfdx = splat(fdx), vfy0 = splat(fy0), vfdy = splat(fdy);
        const f4 vdx0 = splat(dx0), vddx = splat(p.ddx), vdy0 = splat(dy0), vddy = splat(p.ddy);
        const f4 vh = splat(h), vdz = splat(dz), vLy = splat(p.Ly), vG = splat(G), vgh = splat(gh), vwh = splat(wh);
        const f4 vlo = splat(line_lo), vhi = splat(line_hi), vkz = splat(0.14f / wh), vtf = splat(tf);
        const f4 wy_pos = splat(Y - p.Ly), wy_neg = splat(-Y - p.Ly), far = splat(kFar);
        for (int u0 = 0; u0 < W; u0 += 4) {
            const f4 uf = static_cast<float>(u0) + lane;
            const f4 fx = vfx0 + uf * vfdx, fy = vfy0 + uf * vfdy;
            f4 lr = {}, lg = {}, lb = {}, t = vtf;
            f4 lt = {};      // light, for the material tables
            i4 mat = {};     // material (kMat*)
            i4 lab = {0, 0, 0, 0};
            const bool rgb = u0 + 3 >= rgb_lo && u0 <= rgb_hi;
            {
                const i4 inside = has_floor ? (vec::vabs(fx) <= vX) & (vec::vabs(fy) <= vY) : i4{0, 0, 0, 0};
                const bool any_inside = vec::any(inside);
                if (any_inside) {
                    // Clamped so that the index stays in the map; lanes outside are replaced below.
                    const f4 fxc = vec::vmin(vec::vmax(fx, vnX), vX);
                    const f4 fyc = vec::vmin(vec::vmax(fy, vnY), vY);
                    const f4 e = floor_e((fxc + vX) * vcell, (fyc + vY) * vcell, fxc, fyc, shadow_row);
                    if (rgb) {
                        lr = fa[0] * e;
                        lg = fa[1] * e;
                        lb = fa[2] * e;
                    }
                    lt = e;
                }
                if (!vec::all(inside)) {
                    // Walls, band and sky; through the goal mouth the box's floor, back or sides.
                    const f4 dxw = vdx0 + uf * vddx, dyw = vdy0 + uf * vddy;
                    const i4 xpos = dxw > 0.0f, ypos = dyw > 0.0f;
                    f4 tx = sel(xpos, wx_pos, wx_neg) / dxw;
                    f4 ty = sel(ypos, wy_pos, wy_neg) / dyw;
                    tx = sel(tx > 0.0f, tx, far);  // parallel rays (+-0 direction) never hit
                    ty = sel(ty > 0.0f, ty, far);
                    const i4 x_first = tx < ty;
                    const f4 tw = sel(x_first, tx, ty);
                    const f4 z = vh + vdz * tw;
                    const f4 hy = vLy + dyw * tw;
                    const i4 goal = x_first & xpos & (vec::vabs(hy) < vG) & (z < vgh);
                    const i4 sky = z > vwh;
                    const i4 band = (z >= vlo) & (z <= vhi);
                    const f4 e = 0.56f + vkz * z;
                    const i4 out = ~inside;
                    // Selects only where the group mixes surfaces (runs along a row are long).
                    f4 wl = e;
                    i4 wm = i4{} + int{kMatWall};
                    const bool any_band = vec::any(band), any_sky = vec::any(sky);
                    if (any_band) wm = sel(band, i4{} + int{kMatBand}, wm);
                    if (any_sky) {
                        wl = sel(sky, splat(0.8f), wl);
                        wm = sel(sky, i4{} + int{kMatSky}, wm);
                    }
                    if (rgb) {
                        f4 wr = wa[0] * e, wg = wa[1] * e, wb = wa[2] * e;
                        if (any_band) {
                            wr = sel(band, la[0] * e, wr);
                            wg = sel(band, la[1] * e, wg);
                            wb = sel(band, la[2] * e, wb);
                        }
                        if (any_sky) {
                            wr = sel(sky, sr, wr);
                            wg = sel(sky, sg, wg);
                            wb = sel(sky, sb, wb);
                        }
                        lr = any_inside ? sel(out, wr, lr) : wr;
                        lg = any_inside ? sel(out, wg, lg) : wg;
                        lb = any_inside ? sel(out, wb, lb) : wb;
                    }
                    if (any_inside) {
                        lt = sel(out, wl, lt);
                        mat = out & wm;
                        t = sel(out, tw, t);
                    } else {
                        lt = wl;
                        mat = wm;
                        t = tw;
                    }
                    lab = out & ~sky & band & at_lanes(vision::kLine);
                    const i4 into_goal = out & goal;
                    if (vec::any(into_goal)) {
                        const i4 gfloor = has_floor ? (fx <= X + D) & (vec::vabs(fy) <= G) : i4{0, 0, 0, 0};
                        // Lanes not into the goal look up the map's centre: their floor point
                        // can lie far outside the map (near-horizontal rays), and the result
                        // is not used.
                        const i4 gmap = gfloor & into_goal;
                        const f4 gx = sel(gmap, fx, splat(0.0f)), gy = sel(gmap, fy, splat(0.0f));
                        const f4 ef = floor_e((gx + X) * inv_cell, (gy + Y) * inv_cell, gx, gy, true);
                        const f4 tb = (X + D - p.Lx) / dxw;
                        const f4 yb = p.Ly + dyw * tb;
                        const i4 back = vec::vabs(yb) <= G;
                        const f4 ts = (sel(ypos, splat(G), splat(-G)) - p.Ly) / dyw;
                        const f4 tg = sel(back, tb, ts);
                        const f4 eg = sel(back, splat(0.50f), splat(0.42f));
                        const f4 zg = h + dz * tg;
                        const i4 gsky = zg > gh;
                        const f4 eb = eg + (0.1f / gh) * zg;
                        if (rgb) {
                            const f4 gr = sel(gfloor, fa[0] * ef, sel(gsky, sr, ga[0] * eb));
                            const f4 gg = sel(gfloor, fa[1] * ef, sel(gsky, sg, ga[1] * eb));
                            const f4 gb = sel(gfloor, fa[2] * ef, sel(gsky, sb, ga[2] * eb));
                            lr = sel(into_goal, gr, lr);
                            lg = sel(into_goal, gg, lg);
                            lb = sel(into_goal, gb, lb);
                        }
                        const f4 gl = sel(gfloor, ef, sel(gsky, splat(0.8f), eb));
                        const i4 gm = sel(gfloor, i4{} + int{kMatFloor}, sel(gsky, i4{} + int{kMatSky}, i4{} + int{kMatGoal}));
                        lt = sel(into_goal, gl, lt);
                        mat = sel(into_goal, gm, mat);
                        t = sel(into_goal, sel(gfloor, splat(tf), tg), t);
                        const i4 glab = ~(gfloor | gsky) & at_lanes(vision::kGoal);
                        lab = sel(into_goal, glab, lab);
                    }
                }
            }
            if (rgb) {
                vec::store(R + u0, lr);
                vec::store(Gc + u0, lg);
                vec::store(B + u0, lb);
            }
            vec::store(t_row + u0, t);
            if (E) {
                vec::store(E + u0, lt);
                vec::store(M + u0, mat);
            }
            // Lane k's label sits in byte k: OR the lanes together for the four label bytes.
            if (kLabels) {
                std::uint32_t lab4 = 0;
                if (vec::any(lab != 0)) {
                    const i4 l2 = lab | __builtin_shuffle(lab, i4{2, 3, 0, 1});
                    lab4 = static_cast<std::uint32_t>((l2 | __builtin_shuffle(l2, i4{1, 0, 3, 2}))[0]);
                }
                std::memcpy(lab_out + u0, &lab4, sizeof lab4);
            }
        }
    }
    const std::uint32_t all_groups = E ? (W / 8 == 32 ? ~0u : (1u << (W / 8)) - 1) : 0u;
    if (!ball_row) return all_groups;
    std::uint32_t groups = all_groups;
    // The ball, over what the row shows, only in its pixel box.
    const f4 vdx0 = splat(dx0), vddx = splat(p.ddx), vdy0 = splat(dy0), vddy = splat(p.ddy);
    const f4 vdz = splat(dz), vdz2 = splat(dz * dz), vocx = splat(p.ocx), vocy = splat(p.ocy), vocz = splat(p.ocz);
    const f4 vcq = splat(p.cq), vir = splat(inv_r), vldx = splat(p.ldx), vldy = splat(p.ldy), vldz = splat(p.ldz);
    const f4 vamb = splat(amb), vdiff = splat((1.0f - amb) * 1.1f), vtf = splat(tf);
    for (int u0 = p.bu0 & ~3; u0 <= p.bu1; u0 += 4) {
        const f4 uf = static_cast<float>(u0) + lane;
        const f4 t = row_inside ? vtf : vec::load(t_row + u0);
        {
            // Ray-sphere on the unnormalised ray d: |d|^2 s^2 - 2 (d.oc) s + cq = 0, near root.
            const f4 dxw = vdx0 + uf * vddx, dyw = vdy0 + uf * vddy;
            const f4 A = dxw * dxw + dyw * dyw + vdz2;
            const f4 Bq = dxw * vocx + dyw * vocy + vdz * vocz;
            const f4 disc = Bq * Bq - A * vcq;
            const i4 cut = disc >= 0.0f;
            if (!vec::any(cut)) continue;  // the box's corners: no ray meets the sphere
            // The near root is num / A (A > 0): test it without dividing, divide only on a hit.
            const f4 num = Bq - vec::vsqrt(vec::vmax(disc, splat(0.0f)));
            const i4 hit = cut & (num > 0.0f) & (num < t * A);
            if (vec::any(hit)) {
                const f4 inv_a = 1.0f / A;
                const f4 sbv = num * inv_a;
                const f4 nx = (dxw * sbv - vocx) * vir, ny = (dyw * sbv - vocy) * vir;
                const f4 nz = (vdz * sbv - vocz) * vir;
                const f4 ndl = vec::vmax(splat(0.0f), nx * vldx + ny * vldy + nz * vldz);
                // Floor bounce and occlusion make the underside dimmer than ambient.
                const f4 occ = 0.55f + 0.45f * (0.5f + 0.5f * nz);
                const f4 e = vamb * occ + vdiff * ndl;
                f4 br = ba[0] * e, bg = ba[1] * e, bb = ba[2] * e;
                if (highlight) {
                    // Blinn highlight: the view vector is minus the ray.
                    const f4 il = vec::vsqrt(inv_a);  // 1 / |d|
                    const f4 hx = vldx - dxw * il, hy = vldy - dyw * il, hz = vldz - vdz * il;
                    // (n.h / |h|)^2 straight from |h|^2: no square root for the half vector.
                    const f4 nh = nx * hx + ny * hy + nz * hz;
                    const f4 p2 = sel(nh > 0.0f, nh * nh / (hx * hx + hy * hy + hz * hz), splat(0.0f));
                    const f4 p4 = p2 * p2, p8 = p4 * p4, p16 = p8 * p8;
                    const f4 spec = 0.35f * p16 * p16;
                    br += spec;
                    bg += spec;
                    bb += spec;
                }
                vec::store(R + u0, sel(hit, br, vec::load(R + u0)));
                vec::store(Gc + u0, sel(hit, bg, vec::load(Gc + u0)));
                vec::store(B + u0, sel(hit, bb, vec::load(B + u0)));
                // The hit lanes' label bytes become kBall.
                if (kLabels) {
                    const i4 hb = hit & at_lanes(0xFF);
                    const i4 h2 = hb | __builtin_shuffle(hb, i4{2, 3, 0, 1});
                    const std::uint32_t hmask = static_cast<std::uint32_t>((h2 | __builtin_shuffle(h2, i4{1, 0, 3, 2}))[0]);
                    std::uint32_t lab4;
                    std::memcpy(&lab4, lab_out + u0, sizeof lab4);
                    lab4 = (lab4 & ~hmask) | (hmask & (0x01010101u * vision::kBall));
                    std::memcpy(lab_out + u0, &lab4, sizeof lab4);
                }
                groups &= ~(1u << (u0 / 8));
            }
        }
    }
    return groups;
}

void double_labels(const std::uint8_t* half, int half_width, std::uint8_t* full) {
    // Sixteen at a time with byte shuffles (one unpack on SSE2/NEON).
    typedef std::uint8_t v16u8 __attribute__((vector_size(16)));
    static_assert(vision::kCaptureWidth / 2 % 16 == 0, "half rows are whole 16-byte blocks");
    const v16u8 lo = {0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7};
    const v16u8 hi = lo + 8;
    for (int u = 0; u < half_width; u += 16) {
        v16u8 x;
        std::memcpy(&x, half + u, sizeof x);
        const v16u8 a = __builtin_shuffle(x, lo), b = __builtin_shuffle(x, hi);
        std::memcpy(full + 2 * u, &a, sizeof a);
        std::memcpy(full + 2 * u + 16, &b, sizeof b);
    }
}

void Renderer::render(const SceneState& s, Radiance& out, LabelImage* labels) const {
    const int W = grid_width(), H = grid_height();
    if (labels) labels->set_size(vision::kCaptureWidth, vision::kCaptureHeight);
    const Plan p = plan(s);
    std::uint8_t lab[vision::kCaptureWidth];
    for (int v = 0; v < H; ++v) {
        const int base = v * W;
        render_row(p, v, out.r.data() + base, out.g.data() + base, out.b.data() + base,
                   labels ? lab : nullptr);
        if (!labels) continue;
        if (scale_ == 1) {
            std::memcpy(labels->row(v), lab, static_cast<std::size_t>(W));
        } else {
            double_labels(lab, W, labels->row(2 * v));
            std::memcpy(labels->row(2 * v + 1), labels->row(2 * v), static_cast<std::size_t>(2 * W));
        }
    }
}

}  // namespace hal::sim

// The 16-lane AVX-512 row (light and material handed over; labels if asked): the same
// float operations, in the same order, as row_impl's four lanes, so the same bits; only the
// lane count differs. Compiled for AVX-512 in this region only and called only after
// cpu_has_avx512(); no library template is instantiated in here (its out-of-line copy could
// carry AVX-512 code into the rest of the program).
#if defined(__x86_64__) && defined(__GNUC__)
#pragma GCC push_options
#pragma GCC target("avx512f,avx512bw,avx512dq,avx512vl")
// AVX-512F brings FMA, and GCC contracts a * b + c in C++ by default: that would round
// differently from the SSE2 build (which has no FMA).
#pragma GCC optimize("fp-contract=off")
// GCC 12's own intrinsics pass _mm512_undefined_*() through and then warn about it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
namespace hal::sim {

std::uint32_t Renderer::row_avx512(const Plan& p, int v, float* R, float* Gc, float* B,
                                   std::uint8_t* lab_out, float* E, std::int32_t* M) const {
    typedef __m512 F;
    typedef __mmask16 K;
    const FieldConfig& fc = w_.field;
    const int W = grid_width();
    const float X = static_cast<float>(fc.length_cm / 2), Y = static_cast<float>(fc.width_cm / 2);
    const float G = static_cast<float>(fc.goal_width_cm / 2);
    const float D = static_cast<float>(fc.goal_depth_cm);
    const float gh = static_cast<float>(fc.goal_height_cm), wh = static_cast<float>(fc.wall_height_cm);
    const float line_lo = static_cast<float>(fc.line_center_cm - fc.line_width_cm / 2);
    const float line_hi = static_cast<float>(fc.line_center_cm + fc.line_width_cm / 2);
    const float h = cam_.model.mount_height_cm;
    const float r = static_cast<float>(w_.ball.radius_cm);
    const float inv_cell = 1.0f / kMapCell;
    const float* const fl = floor_light_.data();
    const float shadow_r2 = (1.15f * r) * (1.15f * r), inv_shadow_r2 = 1.0f / shadow_r2;
    const RowSetup rs = setup_row(p, v);
    const float dz = rs.dz, tf = rs.tf;
    const float fx0 = rs.fx0, fy0 = rs.fy0, fdx = rs.fdx, fdy = rs.fdy;
    const bool has_floor = rs.has_floor, shadow_row = rs.shadow_row, ball_row = rs.ball_row;
    const float amb = static_cast<float>(cam_.look.ambient);
    const bool highlight = cam_.look.ball_highlight;
    const float inv_r = 1.0f / r;
    const float mx0 = (fx0 + X) * inv_cell, mdx = fdx * inv_cell;
    const float my0 = (fy0 + Y) * inv_cell, mdy = fdy * inv_cell;

    auto bc = [](float x) { return _mm512_set1_ps(x); };
    auto add = [](F a, F b) { return _mm512_add_ps(a, b); };
    auto sub = [](F a, F b) { return _mm512_sub_ps(a, b); };
    auto mul = [](F a, F b) { return _mm512_mul_ps(a, b); };
    auto sel = [](K m, F a, F b) { return _mm512_mask_blend_ps(m, b, a); };
    auto seli = [](K m, __m512i a, __m512i b) { return _mm512_mask_blend_epi32(m, b, a); };
    auto lt = [](F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ); };
    auto le = [](F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OQ); };
    auto vabs = [](F a) { return _mm512_abs_ps(a); };
    const F fa[3] = {bc(floor_alb_[0]), bc(floor_alb_[1]), bc(floor_alb_[2])};
    const F wa[3] = {bc(wall_alb_[0]), bc(wall_alb_[1]), bc(wall_alb_[2])};
    const F la[3] = {bc(line_alb_[0]), bc(line_alb_[1]), bc(line_alb_[2])};
    const F ga[3] = {bc(goal_alb_[0]), bc(goal_alb_[1]), bc(goal_alb_[2])};
    const F ba[3] = {bc(ball_alb_[0]), bc(ball_alb_[1]), bc(ball_alb_[2])};
    const F sr = bc(sky_alb_[0] * 0.8f), sg = bc(sky_alb_[1] * 0.8f), sb = bc(sky_alb_[2] * 0.8f);
    const F zero = _mm512_setzero_ps(), one = bc(1.0f);
    const F vmnx = bc(static_cast<float>(map_nx_)), vCx = bc(p.Cx), vCy = bc(p.Cy);
    const F vks = bc(0.55f * inv_shadow_r2), v045 = bc(0.45f);
    auto floor_e = [&](F mx, F my, F fx, F fy, bool shadow) {
        const F myi = _mm512_cvtepi32_ps(_mm512_cvttps_epi32(my));
        const __m512i idx = _mm512_cvttps_epi32(add(mul(myi, vmnx), mx));
        F e = _mm512_i32gather_ps(idx, fl, 4);
        if (shadow) {
            const F dx = sub(fx, vCx), dy = sub(fy, vCy);
            e = mul(e, _mm512_min_ps(one, add(v045, mul(vks, add(mul(dx, dx), mul(dy, dy))))));
        }
        return e;
    };
    const F lane = _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    const int rgb_lo = ball_row ? (p.bu0 & ~7) : W;
    const int rgb_hi = ball_row ? (p.bu1 | 7) : -1;
    alignas(64) float t_row[vision::kCaptureWidth];
    // Labels (lab_out not null): one byte per lane, the 4-lane row's bits.
    const __m512i line_bit = _mm512_set1_epi32(vision::kLine), goal_bit = _mm512_set1_epi32(vision::kGoal);
    if (rs.row_inside) {
        if (lab_out) std::memset(lab_out, 0, static_cast<std::size_t>(W));
        auto put_floor = [&](int u0, F e) {
            _mm512_storeu_ps(E + u0, e);
            _mm512_storeu_si512(M + u0, _mm512_setzero_si512());
            if (u0 + 15 >= rgb_lo && u0 <= rgb_hi) {
                _mm512_storeu_ps(R + u0, mul(fa[0], e));
                _mm512_storeu_ps(Gc + u0, mul(fa[1], e));
                _mm512_storeu_ps(B + u0, mul(fa[2], e));
            }
        };
        if (!shadow_row) {
            // row_impl steps the map coordinates by 4 columns at a time (one add per step):
            // lanes 4k..4k+3 start k steps further, and each block of 16 is four steps on.
            const F lane4 = _mm512_setr_ps(0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3);
            const F step_m = bc(4 * mdx), step_n = bc(4 * mdy);
            F mx = add(bc(mx0), mul(lane4, bc(mdx))), my = add(bc(my0), mul(lane4, bc(mdy)));
            for (unsigned k = 0xFFF0; k & 0xFFFF; k <<= 4) {
                mx = _mm512_mask_add_ps(mx, static_cast<K>(k), mx, step_m);
                my = _mm512_mask_add_ps(my, static_cast<K>(k), my, step_n);
            }
            for (int u0 = 0; u0 < W; u0 += 16) {
                put_floor(u0, floor_e(mx, my, mx, my, false));
                for (int i = 0; i < 4; ++i) {
                    mx = add(mx, step_m);
                    my = add(my, step_n);
                }
            }
        } else {
            for (int u0 = 0; u0 < W; u0 += 16) {
                const F uf = add(bc(static_cast<float>(u0)), lane);
                put_floor(u0, floor_e(add(bc(mx0), mul(uf, bc(mdx))), add(bc(my0), mul(uf, bc(mdy))),
                                      add(bc(fx0), mul(uf, bc(fdx))), add(bc(fy0), mul(uf, bc(fdy))), true));
            }
        }
    } else {
        const F wx_pos = bc(X - p.Lx), wx_neg = bc(-X - p.Lx);
        const F vX = bc(X), vY = bc(Y), vnX = bc(-X), vnY = bc(-Y), vcell = bc(inv_cell);
        const F vfx0 = bc(fx0), vfdx = bc(fdx), vfy0 = bc(fy0), vfdy = bc(fdy);
        const F vdx0 = bc(rs.dx0), vddx = bc(p.ddx), vdy0 = bc(rs.dy0), vddy = bc(p.ddy);
        const F vh = bc(h), vdz = bc(dz), vLy = bc(p.Ly), vG = bc(G), vgh = bc(gh), vwh = bc(wh);
        const F vlo = bc(line_lo), vhi = bc(line_hi), vkz = bc(0.14f / wh), vtf = bc(tf);
        const F wy_pos = bc(Y - p.Ly), wy_neg = bc(-Y - p.Ly), far = bc(kFar);
        const F v056 = bc(0.56f), v08 = bc(0.8f), vXD = bc(X + D), vtb = bc(X + D - p.Lx);
        const F vgoal_dim = bc(0.1f / gh), vgy_pos = bc(G), vgy_neg = bc(-G), vLyp = bc(p.Ly);
        const __m512i mwall = _mm512_set1_epi32(kMatWall), mband = _mm512_set1_epi32(kMatBand);
        const __m512i msky = _mm512_set1_epi32(kMatSky), mgoal = _mm512_set1_epi32(kMatGoal);
        const __m512i mfloor = _mm512_set1_epi32(kMatFloor);
        for (int u0 = 0; u0 < W; u0 += 16) {
            const F uf = add(bc(static_cast<float>(u0)), lane);
            const F fx = add(vfx0, mul(uf, vfdx)), fy = add(vfy0, mul(uf, vfdy));
            F lr = zero, lg = zero, lb = zero, t = vtf, light = zero;
            __m512i mat = _mm512_setzero_si512(), lab = _mm512_setzero_si512();
            const bool rgb = u0 + 15 >= rgb_lo && u0 <= rgb_hi;
            const K inside = has_floor ? K(le(vabs(fx), vX) & le(vabs(fy), vY)) : K(0);
            if (inside) {
                const F fxc = _mm512_min_ps(_mm512_max_ps(fx, vnX), vX);
                const F fyc = _mm512_min_ps(_mm512_max_ps(fy, vnY), vY);
                const F e = floor_e(mul(add(fxc, vX), vcell), mul(add(fyc, vY), vcell), fxc, fyc, shadow_row);
                if (rgb) {
                    lr = mul(fa[0], e);
                    lg = mul(fa[1], e);
                    lb = mul(fa[2], e);
                }
                light = e;
            }
            if (inside != K(0xFFFF)) {
                const F dxw = add(vdx0, mul(uf, vddx)), dyw = add(vdy0, mul(uf, vddy));
                const K xpos = lt(zero, dxw), ypos = lt(zero, dyw);
                F tx = _mm512_div_ps(sel(xpos, wx_pos, wx_neg), dxw);
                F ty = _mm512_div_ps(sel(ypos, wy_pos, wy_neg), dyw);
                tx = sel(lt(zero, tx), tx, far);
                ty = sel(lt(zero, ty), ty, far);
                const K x_first = lt(tx, ty);
                const F tw = sel(x_first, tx, ty);
                const F z = add(vh, mul(vdz, tw));
                const F hy = add(vLy, mul(dyw, tw));
                const K goal = x_first & xpos & lt(vabs(hy), vG) & lt(z, vgh);
                const K sky = lt(vwh, z);
                const K band = le(vlo, z) & le(z, vhi);
                const F e = add(v056, mul(vkz, z));
                const K out = static_cast<K>(~inside);
                const F wl = sel(sky, v08, e);
                const __m512i wm = seli(sky, msky, seli(band, mband, mwall));
                if (rgb) {
                    lr = sel(out, sel(sky, sr, sel(band, mul(la[0], e), mul(wa[0], e))), lr);
                    lg = sel(out, sel(sky, sg, sel(band, mul(la[1], e), mul(wa[1], e))), lg);
                    lb = sel(out, sel(sky, sb, sel(band, mul(la[2], e), mul(wa[2], e))), lb);
                }
                light = sel(out, wl, light);
                mat = seli(out, wm, mat);
                t = sel(out, tw, t);
                lab = _mm512_maskz_mov_epi32(out & static_cast<K>(~sky) & band, line_bit);
                const K into_goal = out & goal;
                if (into_goal) {
                    const K gfloor = has_floor ? K(le(fx, vXD) & le(vabs(fy), vG)) : K(0);
                    const K gmap = gfloor & into_goal;  // as in row_impl: other lanes read the centre
                    const F gx = sel(gmap, fx, zero), gy = sel(gmap, fy, zero);
                    const F ef = floor_e(mul(add(gx, vX), vcell), mul(add(gy, vY), vcell), gx, gy, true);
                    const F tb = _mm512_div_ps(vtb, dxw);
                    const F yb = add(vLyp, mul(dyw, tb));
                    const K back = le(vabs(yb), vG);
                    const F ts = _mm512_div_ps(sub(sel(ypos, vgy_pos, vgy_neg), vLyp), dyw);
                    const F tg = sel(back, tb, ts);
                    const F eg = sel(back, bc(0.50f), bc(0.42f));
                    const F zg = add(vh, mul(vdz, tg));
                    const K gsky = lt(vgh, zg);
                    const F eb = add(eg, mul(vgoal_dim, zg));
                    if (rgb) {
                        lr = sel(into_goal, sel(gfloor, mul(fa[0], ef), sel(gsky, sr, mul(ga[0], eb))), lr);
                        lg = sel(into_goal, sel(gfloor, mul(fa[1], ef), sel(gsky, sg, mul(ga[1], eb))), lg);
                        lb = sel(into_goal, sel(gfloor, mul(fa[2], ef), sel(gsky, sb, mul(ga[2], eb))), lb);
                    }
                    light = sel(into_goal, sel(gfloor, ef, sel(gsky, v08, eb)), light);
                    mat = seli(into_goal, seli(gfloor, mfloor, seli(gsky, msky, mgoal)), mat);
                    t = sel(into_goal, sel(gfloor, vtf, tg), t);
                    lab = _mm512_mask_mov_epi32(lab, into_goal, _mm512_maskz_mov_epi32(static_cast<K>(~(gfloor | gsky)), goal_bit));
                }
            }
            if (lab_out) _mm_storeu_si128(reinterpret_cast<__m128i*>(lab_out + u0), _mm512_cvtepi32_epi8(lab));
            if (rgb) {
                _mm512_storeu_ps(R + u0, lr);
                _mm512_storeu_ps(Gc + u0, lg);
                _mm512_storeu_ps(B + u0, lb);
            }
            _mm512_store_ps(t_row + u0, t);
            _mm512_storeu_ps(E + u0, light);
            _mm512_storeu_si512(M + u0, mat);
        }
    }
    const std::uint32_t all_groups = W / 8 == 32 ? ~0u : (1u << (W / 8)) - 1;
    if (!ball_row) return all_groups;
    std::uint32_t groups = all_groups;
    const float dx0 = rs.dx0, dy0 = rs.dy0;
    const F vdx0 = bc(dx0), vddx = bc(p.ddx), vdy0 = bc(dy0), vddy = bc(p.ddy);
    const F vdz = bc(dz), vdz2 = bc(dz * dz), vocx = bc(p.ocx), vocy = bc(p.ocy), vocz = bc(p.ocz);
    const F vcq = bc(p.cq), vir = bc(inv_r), vldx = bc(p.ldx), vldy = bc(p.ldy), vldz = bc(p.ldz);
    const F vamb = bc(amb), vdiff = bc((1.0f - amb) * 1.1f), vtf = bc(tf);
    const F v055 = bc(0.55f), v045b = bc(0.45f), v05 = bc(0.5f), v035 = bc(0.35f);
    // row_impl's groups of 4 from bu0 & ~3 through the one holding bu1.
    const int lo4 = p.bu0 & ~3, hi4 = p.bu1 | 3;
    for (int u0 = lo4 & ~15; u0 <= p.bu1; u0 += 16) {
        const int a = lo4 > u0 ? lo4 - u0 : 0, b = hi4 - u0 < 15 ? hi4 - u0 : 15;
        const K valid = static_cast<K>(((1u << (b + 1)) - 1) & ~((1u << a) - 1));
        const F uf = add(bc(static_cast<float>(u0)), lane);
        const F t = rs.row_inside ? vtf : _mm512_load_ps(t_row + u0);
        const F dxw = add(vdx0, mul(uf, vddx)), dyw = add(vdy0, mul(uf, vddy));
        const F A = add(add(mul(dxw, dxw), mul(dyw, dyw)), vdz2);
        const F Bq = add(add(mul(dxw, vocx), mul(dyw, vocy)), mul(vdz, vocz));
        const F disc = sub(mul(Bq, Bq), mul(A, vcq));
        const K cut = valid & _mm512_cmp_ps_mask(disc, zero, _CMP_GE_OQ);
        if (!cut) continue;
        const F num = sub(Bq, _mm512_sqrt_ps(_mm512_max_ps(disc, zero)));
        const K hit = cut & lt(zero, num) & lt(num, mul(t, A));
        if (!hit) continue;
        const F inv_a = _mm512_div_ps(one, A);
        const F sbv = mul(num, inv_a);
        const F nx = mul(sub(mul(dxw, sbv), vocx), vir), ny = mul(sub(mul(dyw, sbv), vocy), vir);
        const F nz = mul(sub(mul(vdz, sbv), vocz), vir);
        const F ndl = _mm512_max_ps(zero, add(add(mul(nx, vldx), mul(ny, vldy)), mul(nz, vldz)));
        const F occ = add(v055, mul(v045b, add(v05, mul(v05, nz))));
        const F e = add(mul(vamb, occ), mul(vdiff, ndl));
        F br = mul(ba[0], e), bg = mul(ba[1], e), bb = mul(ba[2], e);
        if (highlight) {
            const F il = _mm512_sqrt_ps(inv_a);
            const F hx = sub(vldx, mul(dxw, il)), hy = sub(vldy, mul(dyw, il)), hz = sub(vldz, mul(vdz, il));
            const F nh = add(add(mul(nx, hx), mul(ny, hy)), mul(nz, hz));
            const F hh = add(add(mul(hx, hx), mul(hy, hy)), mul(hz, hz));
            const F p2 = sel(lt(zero, nh), _mm512_div_ps(mul(nh, nh), hh), zero);
            const F p4 = mul(p2, p2), p8 = mul(p4, p4), p16 = mul(p8, p8);
            const F spec = mul(mul(v035, p16), p16);
            br = add(br, spec);
            bg = add(bg, spec);
            bb = add(bb, spec);
        }
        _mm512_mask_storeu_ps(R + u0, hit, br);
        _mm512_mask_storeu_ps(Gc + u0, hit, bg);
        _mm512_mask_storeu_ps(B + u0, hit, bb);
        if (lab_out) _mm_mask_storeu_epi8(lab_out + u0, hit, _mm_set1_epi8(static_cast<char>(vision::kBall)));
        if (hit & 0xFF) groups &= ~(1u << (u0 / 8));
        if (hit & 0xFF00) groups &= ~(1u << (u0 / 8 + 1));
    }
    return groups;
}

}  // namespace hal::sim
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif
