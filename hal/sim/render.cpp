// The renderer's set-up and its frame: materials and the floor's light map (built once), the
// lens and heading of an instant (plan), projection of field points, and render(), which runs
// the row caster (render_row.cpp; render_avx512.cpp with AVX-512) over every grid row.
#include "hal/sim/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "vision/classifier.hpp"

namespace hal::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Cheap repeatable hash texture in [-1, 1].
float hash_noise(int x, int y) {
    std::uint32_t h = static_cast<std::uint32_t>(x) * 374761393u + static_cast<std::uint32_t>(y) * 668265263u;
    h = (h ^ (h >> 13)) * 1274126177u;
    h ^= h >> 16;
    return static_cast<float>(h & 0xFFFF) / 32767.5f - 1.0f;
}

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
