// The row caster: floor, walls with the purple band, the goal box and the shaded ball, four
// rays at a time with selects instead of branches (sixteen on a CPU with AVX-512: the same
// operations, render_avx512.cpp).
#include <cstring>

#include "hal/sim/render.hpp"
#include "vision/classifier.hpp"

namespace hal::sim {
namespace {

using vec::f4;
using vec::i4;

static_assert(vision::kCaptureWidth % 8 == 0, "rows are processed 4 pixels at a time, at scale 1 and 2");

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

}  // namespace hal::sim
