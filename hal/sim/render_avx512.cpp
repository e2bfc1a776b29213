// The renderer's 16-lane AVX-512 row: the same float operations as the four-lane row
// (render_row.cpp), chosen at run time.
#include "hal/sim/render.hpp"
#include "vision/classifier.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>  // AVX-512 row path, used only behind a run-time check
#endif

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
