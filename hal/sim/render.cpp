// Ray casting of floor, walls with the purple band, the goal box and the shaded ball.
#include "hal/sim/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "vision/classifier.hpp"

namespace hal::sim {
namespace {

constexpr float kFar = 1e9f;
constexpr double kDeg = M_PI / 180.0;
constexpr float kMapCell = 2.0f;  // cm

// GCC/Clang vector extensions: SSE2 on x86-64, NEON on ARM, plain code elsewhere.
typedef float v4f __attribute__((vector_size(16)));
typedef int v4i __attribute__((vector_size(16)));
typedef std::uint8_t v4u8 __attribute__((vector_size(4)));
static_assert(vision::kCaptureWidth % 8 == 0, "rows are processed 4 pixels at a time, at scale 1 and 2");

v4f load4(const float* p) {
    v4f x;
    std::memcpy(&x, p, sizeof x);
    return x;
}
void store4(float* p, v4f x) { std::memcpy(p, &x, sizeof x); }
bool all_lanes(v4i m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
bool no_lanes(v4i m) { return (m[0] | m[1] | m[2] | m[3]) == 0; }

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
    a_.resize(kCapturePixels);
    b_.resize(kCapturePixels);
    k_.resize(kCapturePixels);
    s_floor_.resize(kCapturePixels);
    floor_x_.resize(kCapturePixels);
    inv_a_.resize(kCapturePixels);
    floor_y_.resize(kCapturePixels);
    const double ct = std::cos(m.tilt_deg * kDeg), st = std::sin(m.tilt_deg * kDeg);
    const double cp = std::cos(m.pan_deg * kDeg), sp = std::sin(m.pan_deg * kDeg);
    scale_ = cam.render_scale;
    const double half = scale_ / 2.0;  // ray through the centre of each grid cell
    for (int v = 0; v < H / scale_; ++v) {
        for (int u = 0; u < W / scale_; ++u) {
            const double F = 1.0, L = -(u * scale_ + half - cx_) / f_, U = -(v * scale_ + half - cy_) / f_;
            const double x = ct * F - st * U, z = st * F + ct * U;
            const double xr = cp * x - sp * L, yr = sp * x + cp * L;
            double hl = std::sqrt(xr * xr + yr * yr);
            if (hl < 1e-9) hl = 1e-9;
            const int i = v * (W / scale_) + u;
            a_[i] = static_cast<float>(xr / hl);
            b_[i] = static_cast<float>(yr / hl);
            k_[i] = static_cast<float>(z / hl);
            s_floor_[i] = z < 0 ? static_cast<float>(-m.mount_height_cm / (z / hl)) : kFar;
            inv_a_[i] = static_cast<float>(1.0 / (1.0 + (z / hl) * (z / hl)));
            floor_x_[i] = a_[i] * s_floor_[i];
            floor_y_[i] = b_[i] * s_floor_[i];
        }
    }

    const SceneLook& look = cam.look;
    for (int c = 0; c < 3; ++c) {
        floor_alb_[c] = srgb_to_linear(look.floor_rgb[c]);
        wall_alb_[c] = srgb_to_linear(look.wall_rgb[c]);
        line_alb_[c] = srgb_to_linear(look.line_rgb[c]);
        goal_alb_[c] = srgb_to_linear(look.goal_rgb[c]);
        ball_alb_[c] = srgb_to_linear(look.ball_rgb[c]);
        sky_alb_[c] = srgb_to_linear(look.sky_rgb[c]);
    }

    // Floor light: four overhead lamps (cosine / distance^2), darker where walls shade it,
    // times a faint carpet mottle.
    const FieldConfig& fc = world.field;
    const double X = fc.length_cm / 2, Y = fc.width_cm / 2;
    map_nx_ = static_cast<int>(std::ceil((fc.length_cm + fc.goal_depth_cm) / kMapCell)) + 1;
    map_ny_ = static_cast<int>(std::ceil(fc.width_cm / kMapCell)) + 1;
    floor_light_.resize(static_cast<std::size_t>(map_nx_) * map_ny_);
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

void Renderer::render(const SceneState& s, Radiance& out, LabelImage* labels) const {
    const FieldConfig& fc = w_.field;
    const SceneLook& look = cam_.look;
    const int W = grid_width(), H = grid_height(), S = scale_;
    if (labels) labels->set_size(vision::kCaptureWidth, vision::kCaptureHeight);
    const float X = static_cast<float>(fc.length_cm / 2), Y = static_cast<float>(fc.width_cm / 2);
    const float G = static_cast<float>(fc.goal_width_cm / 2);
    const float D = static_cast<float>(fc.goal_depth_cm);
    const float gh = static_cast<float>(fc.goal_height_cm), wh = static_cast<float>(fc.wall_height_cm);
    const float line_lo = static_cast<float>(fc.line_center_cm - fc.line_width_cm / 2);
    const float line_hi = static_cast<float>(fc.line_center_cm + fc.line_width_cm / 2);
    const float h = cam_.model.mount_height_cm;
    const float c = static_cast<float>(std::cos(s.robot.theta_rad));
    const float sn = static_cast<float>(std::sin(s.robot.theta_rad));
    float Lx, Ly;
    lens_world(s, Lx, Ly);

    // Ball: centre, light direction toward the lamps, and the pixels it can cover.
    const float r = static_cast<float>(w_.ball.radius_cm);
    const float Cx = static_cast<float>(s.ball_x_cm), Cy = static_cast<float>(s.ball_y_cm);
    const float ocx = Cx - Lx, ocy = Cy - Ly, ocz = r - h;
    const float cq = ocx * ocx + ocy * ocy + ocz * ocz - r * r;
    int bu0 = 0, bu1 = -1, bv0 = 0, bv1 = -1;
    if (cq <= 0) {
        bu0 = bv0 = 0;
        bu1 = W - 1;
        bv1 = H - 1;
    } else {
        // Exact extent of the sphere's outline: the image lines u = const whose planes through
        // the lens touch the sphere solve (Z^2 - r^2) w^2 - 2 f X Z w + f^2 (X^2 - r^2) = 0,
        // w = u - cx (camera X right, Y down, Z forward); likewise for v with Y.
        double umin = 0, umax = 0, vmin = 0, vmax = 0;
        double cxc, cyc, czc;
        to_camera(s, Cx, Cy, r, cxc, cyc, czc);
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
        if (!all) {
            // The sphere reaches behind the lens plane: test the whole frame.
            bu1 = W - 1;
            bv1 = H - 1;
        } else if (umax >= 0 && umin < W * S && vmax >= 0 && vmin < H * S) {
            bu0 = std::max(0, static_cast<int>(std::floor(umin / S)) - 1);
            bu1 = std::min(W - 1, static_cast<int>(std::floor(umax / S)) + 1);
            bv0 = std::max(0, static_cast<int>(std::floor(vmin / S)) - 1);
            bv1 = std::min(H - 1, static_cast<int>(std::floor(vmax / S)) + 1);
        }
    }
    float ldx = 0, ldy = 0, ldz = 0;
    {
        const double Hl = look.light_height_cm;
        for (double lx : {-X / 2.0, X / 2.0})
            for (double ly : {-Y / 2.0, Y / 2.0}) {
                const double dx = lx - Cx, dy = ly - Cy, dz = Hl - r;
                const double d2 = dx * dx + dy * dy + dz * dz;
                const double wgt = 1.0 / (d2 * std::sqrt(d2));
                ldx += static_cast<float>(dx * wgt);
                ldy += static_cast<float>(dy * wgt);
                ldz += static_cast<float>(dz * wgt);
            }
        const float n = std::sqrt(ldx * ldx + ldy * ldy + ldz * ldz);
        ldx /= n;
        ldy /= n;
        ldz /= n;
    }
    const float amb = static_cast<float>(look.ambient);
    const float shadow_r2 = (1.15f * r) * (1.15f * r), inv_shadow_r2 = 1.0f / shadow_r2;
    const float inv_cell = 1.0f / kMapCell;
    const float* fl = floor_light_.data();
    const int mnx = map_nx_;
    float* R = out.r.data();
    float* Gc = out.g.data();
    float* B = out.b.data();
    // Local copies: stores through R/Gc/B could otherwise alias the member arrays and force
    // reloads on every pixel.
    const float floor_alb[3] = {floor_alb_[0], floor_alb_[1], floor_alb_[2]};
    const float wall_alb[3] = {wall_alb_[0], wall_alb_[1], wall_alb_[2]};
    const float line_alb[3] = {line_alb_[0], line_alb_[1], line_alb_[2]};
    const float goal_alb[3] = {goal_alb_[0], goal_alb_[1], goal_alb_[2]};
    const float ball_alb[3] = {ball_alb_[0], ball_alb_[1], ball_alb_[2]};
    const float sky_alb[3] = {sky_alb_[0], sky_alb_[1], sky_alb_[2]};
    const float* const ray_a = a_.data();
    const float* const ray_b = b_.data();
    const float* const ray_k = k_.data();
    const float* const ray_sf = s_floor_.data();
    const float* const ray_fx = floor_x_.data();
    const float* const ray_fy = floor_y_.data();
    const bool highlight = look.ball_highlight;
    const float* const ray_inv_a = inv_a_.data();
    const float inv_r = 1.0f / r;

    for (int v = 0; v < H; ++v) {
        const bool ball_row = v >= bv0 && v <= bv1;
        // Labels go to a local row first: byte stores through an outside pointer may alias
        // anything and would force the compiler to reload every value on every pixel.
        std::uint8_t lab_buf[vision::kCaptureWidth];
        auto put_label = [&](int u, std::uint8_t lab) { lab_buf[u] = lab; };
        // Any pixel: floor, walls, goal box, ball.
        auto full = [&](int u) __attribute__((always_inline)) {
            const int i = v * W + u;
            const float sf = ray_sf[i];
            const float fxr = ray_fx[i], fyr = ray_fy[i];
            const float fx = Lx + fxr * c - fyr * sn, fy = Ly + fxr * sn + fyr * c;
            float t, lr, lg, lb, aw = 0, bw = 0;
            const float k = ray_k[i];
            std::uint8_t lab = 0;
            // x, y are inside the field or the goal box, so the map indices are in range.
            auto floor_at = [&](float x, float y) {
                const int ix = static_cast<int>((x + X) * inv_cell), iy = static_cast<int>((y + Y) * inv_cell);
                float e = fl[iy * mnx + ix];
                const float dx = x - Cx, dy = y - Cy, d2 = dx * dx + dy * dy;
                if (d2 < shadow_r2) e *= 1.0f - 0.55f * (1.0f - d2 / shadow_r2);
                lr = floor_alb[0] * e;
                lg = floor_alb[1] * e;
                lb = floor_alb[2] * e;
            };
            auto paint = [&](const float* alb, float e) {
                lr = alb[0] * e;
                lg = alb[1] * e;
                lb = alb[2] * e;
            };
            if (std::fabs(fx) <= X && std::fabs(fy) <= Y) {
                t = sf;
                floor_at(fx, fy);
            } else {
                const float a = ray_a[i], b = ray_b[i];
                aw = a * c - b * sn;
                bw = a * sn + b * c;
                const float tx = aw > 0 ? (X - Lx) / aw : aw < 0 ? (-X - Lx) / aw : kFar;
                const float ty = bw > 0 ? (Y - Ly) / bw : bw < 0 ? (-Y - Ly) / bw : kFar;
                float z;
                bool goal = false;
                if (tx < ty) {
                    t = tx;
                    const float hy = Ly + bw * t;
                    z = h + k * t;
                    goal = aw > 0 && std::fabs(hy) < G && z < gh;
                } else {
                    t = ty;
                    z = h + k * t;
                }
                if (goal) {
                    if (sf < kFar && fx <= X + D && std::fabs(fy) <= G) {
                        t = sf;
                        floor_at(fx, fy);
                    } else {
                        const float tb = (X + D - Lx) / aw;
                        const float yb = Ly + bw * tb;
                        float e;
                        if (std::fabs(yb) <= G) {
                            t = tb;
                            e = 0.50f;
                        } else {
                            t = ((bw > 0 ? G : -G) - Ly) / bw;
                            e = 0.42f;
                        }
                        z = h + k * t;
                        if (z > gh) {
                            paint(sky_alb, 0.8f);
                        } else {
                            paint(goal_alb, e + 0.1f * z / gh);
                            lab = vision::kGoal;
                        }
                    }
                } else if (z > wh) {
                    paint(sky_alb, 0.8f);
                } else {
                    const float e = 0.56f + 0.14f * z / wh;
                    if (z >= line_lo && z <= line_hi) {
                        paint(line_alb, e);
                        lab = vision::kLine;
                    } else {
                        paint(wall_alb, e);
                    }
                }
            }
            if (ball_row && u >= bu0 && u <= bu1) {
                if (t == sf) {  // floor hit: the world direction was not needed until now
                    aw = ray_a[i] * c - ray_b[i] * sn;
                    bw = ray_a[i] * sn + ray_b[i] * c;
                }
                const float A = 1.0f + k * k;
                const float Bq = aw * ocx + bw * ocy + k * ocz;
                const float disc = Bq * Bq - A * cq;
                if (disc >= 0) {
                    const float inv_a = ray_inv_a[i];
                    const float sb = (Bq - std::sqrt(disc)) * inv_a;
                    if (sb > 0 && sb < t) {
                        const float nx = (aw * sb - ocx) * inv_r, ny = (bw * sb - ocy) * inv_r,
                                    nz = (k * sb - ocz) * inv_r;
                        const float ndl = std::max(0.0f, nx * ldx + ny * ldy + nz * ldz);
                        // Floor bounce and occlusion make the underside dimmer than ambient.
                        const float occ = 0.55f + 0.45f * (0.5f + 0.5f * nz);
                        float e = (amb * occ + (1.0f - amb) * 1.1f * ndl);
                        paint(ball_alb, e);
                        if (highlight) {
                            // Blinn highlight: view vector is minus the ray.
                            const float il = std::sqrt(inv_a);
                            float hx = ldx - aw * il, hy = ldy - bw * il, hz = ldz - k * il;
                            const float hn = 1.0f / std::sqrt(hx * hx + hy * hy + hz * hz);
                            const float ndh = std::max(0.0f, (nx * hx + ny * hy + nz * hz) * hn);
                            const float p2 = ndh * ndh, p4 = p2 * p2, p8 = p4 * p4, p16 = p8 * p8;
                            const float spec = 0.35f * p16 * p16;
                            lr += spec;
                            lg += spec;
                            lb += spec;
                        }
                        lab = vision::kBall;
                    }
                }
            }
            R[i] = lr;
            Gc[i] = lg;
            B[i] = lb;
            put_label(u, lab);
        };
        // Four pixels at a time find the plain floor hits (most of the image) with vector
        // arithmetic; the rest, and anything the ball may cover, take the full path.
        const int base = v * W;
        for (int u0 = 0; u0 < W; u0 += 4) {
            v4f fxr, fyr;
            std::memcpy(&fxr, &ray_fx[base + u0], sizeof fxr);
            std::memcpy(&fyr, &ray_fy[base + u0], sizeof fyr);
            v4f fx = Lx + fxr * c - fyr * sn, fy = Ly + fxr * sn + fyr * c;
            const v4i inside = (fx <= X) & (fx >= -X) & (fy <= Y) & (fy >= -Y);
            const v4f fx_raw = fx, fy_raw = fy;
            fx = fx < -X ? -X : fx > X ? X : fx;  // keep the index conversion in range
            fy = fy < -Y ? -Y : fy > Y ? Y : fy;
            const v4i ix = __builtin_convertvector((fx + X) * inv_cell, v4i);
            const v4i iy = __builtin_convertvector((fy + Y) * inv_cell, v4i);
            const v4i idx = iy * mnx + ix;
            const v4f dx = fx - Cx, dy = fy - Cy, d2 = dx * dx + dy * dy;
            const v4f shade = d2 < shadow_r2 ? 1.0f - 0.55f * (1.0f - d2 * inv_shadow_r2) : 1.0f;
            const v4i lane = u0 + v4i{0, 1, 2, 3};
            const v4i in_box = ball_row ? (lane >= bu0) & (lane <= bu1) : v4i{0, 0, 0, 0};
            const v4f e_floor = v4f{fl[idx[0]], fl[idx[1]], fl[idx[2]], fl[idx[3]]} * shade;
            v4f lr = floor_alb[0] * e_floor, lg = floor_alb[1] * e_floor, lb = floor_alb[2] * e_floor;
            v4i lab = {0, 0, 0, 0};
            v4i slow = in_box;  // lanes the ball may cover, or that see into the goal box
            if (!all_lanes(inside)) {
                // Walls, band and sky, as full() computes them, lane by lane in vector form;
                // the goal box is rare and takes the full path.
                const v4f a = load4(ray_a + base + u0), b = load4(ray_b + base + u0);
                const v4f k = load4(ray_k + base + u0);
                const v4f aw = a * c - b * sn, bw = a * sn + b * c;
                const v4f tx = aw > 0 ? (X - Lx) / aw : aw < 0 ? (-X - Lx) / aw : kFar;
                const v4f ty = bw > 0 ? (Y - Ly) / bw : bw < 0 ? (-Y - Ly) / bw : kFar;
                const v4i x_first = tx < ty;
                const v4f t = x_first ? tx : ty;
                const v4f z = h + k * t;
                const v4f hy = Ly + bw * t;
                const v4i goal = x_first & (aw > 0) & (hy < G) & (hy > -G) & (z < gh);
                const v4i sky = z > wh;
                const v4i band = (z >= line_lo) & (z <= line_hi);
                const v4f e = 0.56f + 0.14f * z / wh;
                const float sr = sky_alb[0] * 0.8f, sg = sky_alb[1] * 0.8f, sb = sky_alb[2] * 0.8f;
                const v4f wr = band ? line_alb[0] * e : wall_alb[0] * e;
                const v4f wg = band ? line_alb[1] * e : wall_alb[1] * e;
                const v4f wb = band ? line_alb[2] * e : wall_alb[2] * e;
                lr = inside ? lr : sky ? sr : wr;
                lg = inside ? lg : sky ? sg : wg;
                lb = inside ? lb : sky ? sb : wb;
                lab = (inside | sky | ~band) != 0 ? 0 : v4i{} + static_cast<int>(vision::kLine);
                const v4i into_goal = ~inside & goal;
                if (!no_lanes(into_goal)) {
                    // Through the goal mouth: the box's floor, else its back or side wall.
                    const v4f sf = load4(ray_sf + base + u0);
                    const v4i gfloor = (sf < kFar) & (fx_raw <= X + D) & (fy_raw <= G) & (fy_raw >= -G);
                    const v4f gx = gfloor ? fx_raw : 0.0f, gy = gfloor ? fy_raw : 0.0f;
                    const v4i gix = __builtin_convertvector((gx + X) * inv_cell, v4i);
                    const v4i giy = __builtin_convertvector((gy + Y) * inv_cell, v4i);
                    const v4i gi = giy * mnx + gix;
                    const v4f gdx = gx - Cx, gdy = gy - Cy, gd2 = gdx * gdx + gdy * gdy;
                    const v4f gshade = gd2 < shadow_r2 ? 1.0f - 0.55f * (1.0f - gd2 / shadow_r2) : 1.0f;
                    const v4f ef = v4f{fl[gi[0]], fl[gi[1]], fl[gi[2]], fl[gi[3]]} * gshade;
                    const v4f tb = (X + D - Lx) / aw;
                    const v4f yb = Ly + bw * tb;
                    const v4i back = (yb <= G) & (yb >= -G);
                    const v4f Gv = v4f{} + G, mGv = v4f{} - G;
                    const v4f ts = ((bw > 0 ? Gv : mGv) - Ly) / bw;
                    const v4f tg = back ? tb : ts;
                    const v4f eg = (back ? v4f{} + 0.50f : v4f{} + 0.42f);
                    const v4f zg = h + k * tg;
                    const v4i gsky = zg > gh;
                    const v4f eb = eg + 0.1f * zg / gh;
                    const v4f gr = gfloor ? floor_alb[0] * ef : gsky ? sr : goal_alb[0] * eb;
                    const v4f gg = gfloor ? floor_alb[1] * ef : gsky ? sg : goal_alb[1] * eb;
                    const v4f gb = gfloor ? floor_alb[2] * ef : gsky ? sb : goal_alb[2] * eb;
                    lr = into_goal ? gr : lr;
                    lg = into_goal ? gg : lg;
                    lb = into_goal ? gb : lb;
                    const v4i glab = (gfloor | gsky) != 0 ? 0 : v4i{} + static_cast<int>(vision::kGoal);
                    lab = into_goal ? glab : lab;
                }
            }
            store4(R + base + u0, lr);
            store4(Gc + base + u0, lg);
            store4(B + base + u0, lb);
            const v4u8 lab8 = __builtin_convertvector(lab, v4u8);
            std::memcpy(lab_buf + u0, &lab8, sizeof lab8);
            if (!no_lanes(slow))
                for (int j = 0; j < 4; ++j)
                    if (slow[j]) full(u0 + j);
        }
        if (labels) {
            if (S == 1) {
                std::memcpy(labels->row(v), lab_buf, static_cast<std::size_t>(W));
            } else {
                std::uint8_t* l0 = labels->row(2 * v);
                // Each label twice: sixteen at a time with byte shuffles (one unpack on SSE2/NEON).
                typedef std::uint8_t v16u8 __attribute__((vector_size(16)));
                static_assert(vision::kCaptureWidth / 2 % 16 == 0, "half rows are whole 16-byte blocks");
                const v16u8 lo = {0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7};
                const v16u8 hi = lo + 8;
                for (int u = 0; u < W; u += 16) {
                    v16u8 x;
                    std::memcpy(&x, lab_buf + u, sizeof x);
                    const v16u8 a = __builtin_shuffle(x, lo), b = __builtin_shuffle(x, hi);
                    std::memcpy(l0 + 2 * u, &a, sizeof a);
                    std::memcpy(l0 + 2 * u + 16, &b, sizeof b);
                }
                std::memcpy(labels->row(2 * v + 1), l0, static_cast<std::size_t>(2 * W));
            }
        }
    }
}

}  // namespace hal::sim
