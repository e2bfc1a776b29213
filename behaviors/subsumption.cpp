// One control cycle: update memory, decide which levels are active, apply the wiring's
// suppressions and inhibitions, and run the one module whose output reaches the motors.
#include "behaviors/subsumption.hpp"

#include <cmath>
#include <cstdlib>

#include "behaviors/line_schema.hpp"
#include "vision/image.hpp"

namespace behaviors {

Side SideRng::next_side() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (z >> 63) ? Side::left : Side::right;
}

namespace {

float clampf(float v, float lim) { return v > lim ? lim : (v < -lim ? -lim : v); }

float turn_sign(Side s) { return s == Side::left ? 1.0f : -1.0f; }

}  // namespace

bool Controller::init(const BehaviorConfig& cfg, const J48Tree& avoid_tree, std::string& error) {
    if (avoid_tree.empty()) {
        error = "behaviors: the avoid tree is not loaded";
        return false;
    }
    if (avoid_tree.attribute_count() != kLineAttributeCount) {
        error = "behaviors: the avoid tree was not read with the line-feature schema";
        return false;
    }
    const int c = avoid_tree.class_index(cfg.avoid_collision_label);
    if (c < 0) {
        error = "behaviors: the avoid tree has no class '" + cfg.avoid_collision_label +
                "' (avoid_collision_label)";
        return false;
    }
    cfg_ = cfg;
    tree_ = &avoid_tree;
    collision_class_ = c;
    const float fx[Footprint::kPoints] = {cfg.body_front_cm, cfg.body_front_cm, cfg.fork_tip_cm,
                                          cfg.fork_tip_cm, -cfg.body_rear_cm, -cfg.body_rear_cm};
    const float fy[Footprint::kPoints] = {cfg.body_half_width_cm, -cfg.body_half_width_cm, cfg.fork_tip_half_cm,
                                          -cfg.fork_tip_half_cm, cfg.body_half_width_cm, -cfg.body_half_width_cm};
    for (int k = 0; k < Footprint::kPoints; ++k) {
        footprint_.x_cm[k] = fx[k];
        footprint_.y_cm[k] = fy[k];
    }
    reset();
    return true;
}

void Controller::reset() {
    memory_ = Memory{};
    rng_ = SideRng(static_cast<std::uint64_t>(cfg_.seed));
    report_ = ArbiterReport{};
    stats_ = ControllerStats{};
    search_drawn_ = Side::unknown;
    search_forced_ = Side::unknown;
    search_source_ = -1;
    search_since_us_ = wander_until_us_ = first_step_us_ = -1;
    shot_start_us_ = shot_kick_end_us_ = shot_end_us_ = -1;
    shot_mm_s_ = 0;
    shot_goal_cm_ = 0;
    last_step_us_ = -1;
    last_trans_mm_s_ = 0;
    last_rot_deg_s_ = 0;
    wanted_trans_mm_s_ = wanted_rot_deg_s_ = 0;
    stalled_since_us_ = -1;
    ball_aim_off_deg_ = 0;
    escape_ = false;
    prev_ball_ = prev_goal_ = prev_line_ = vision::ObjectObservation{};
    prev_valid_ = false;
    static_since_us_ = -1;
    avoid_start_us_ = avoid_turn_at_us_ = avoid_end_us_ = -1;
    avoid_rot_deg_s_ = 0;
    avoid_trans_sign_ = -1;
    avoid_flips_ = 0;
    avoid_keep_rot_ = false;
    wall_map_.reset();
    odo_ = Odometry{};
    odo_v_cm_s_ = odo_w_rad_s_ = 0;
    guard_until_us_ = -1;
    guard_trans_mm_s_ = guard_rot_deg_s_ = 0;
    via_active_ = false;
    via_phase_ = 0;
    via_since_us_ = via_done_us_ = -1;
    guard_commit_until_us_ = -1;
    guard_commit_left_ = false;
}

// Search module: turn on the spot toward its input side. A centred last sighting means "it was
// straight ahead and is gone": turn toward the last lateral side; no side at all: a random one,
// drawn once per search so the robot does not dither.
void Controller::command_search(Side side, Side lateral, float rot_deg_s, bool goal_input, std::int64_t now_us,
                                MotionCommand& out) {
    const int source = goal_input ? 1 : 0;
    if (source != search_source_) {
        search_source_ = source;
        search_drawn_ = Side::unknown;
        search_forced_ = Side::unknown;
    }
    // Out of sight for a whole circle of turning (avoid manoeuvres included): a straight leg,
    // then at least another circle of turning before the next.
    const Sighting& target = goal_input ? memory_.goal : memory_.ball;
    if (cfg_.search_wander_us > 0 && rot_deg_s > 0) {
        const auto circle_us = static_cast<std::int64_t>(360.0f / rot_deg_s * 1e6f) + cfg_.search_wander_margin_us;
        const std::int64_t lost_since = target.last_seen_us >= 0 ? target.last_seen_us : first_step_us_;
        if (search_since_us_ < lost_since) search_since_us_ = lost_since;
        if (now_us >= wander_until_us_ && now_us - search_since_us_ >= circle_us) {
            wander_until_us_ = now_us + cfg_.search_wander_us;
            search_since_us_ = wander_until_us_;
        }
        if (now_us < wander_until_us_) {
            out.trans_mm_s = static_cast<std::int32_t>(std::lround(cfg_.search_wander_mm_s));
            out.rot_deg_s = 0;
            return;
        }
    }
    Side s = side == Side::centre ? lateral : side;
    if (search_forced_ != Side::unknown) s = search_forced_;
    if (s == Side::unknown || s == Side::centre) {
        if (search_drawn_ == Side::unknown && cfg_.search_away_from_wall && memory_.wall.seen_now &&
            memory_.wall.bearing_known && std::fabs(memory_.wall.bearing_deg) > cfg_.avoid_line_side_deg)
            search_drawn_ = memory_.wall.bearing_deg > 0 ? Side::right : Side::left;
        if (search_drawn_ == Side::unknown) search_drawn_ = rng_.next_side();
        s = search_drawn_;
    }
    out.trans_mm_s = 0;
    out.rot_deg_s = static_cast<std::int32_t>(std::lround(turn_sign(s) * rot_deg_s));
}

// Servo module: turn toward a bearing in proportion to it and drive forward with a speed that
// ramps down near the target. Its normal input is the ball; approaching goal suppresses it
// with the goal's bearing, a creep speed and the goal's gains.
void Controller::command_servo(bool goal_input, MotionCommand& out) {
    const Sighting& t = goal_input ? memory_.goal : memory_.ball;
    float gain, max_rot, min_rot, deadband, max_mm_s, min_mm_s, slow_cm, turn_only;
    if (goal_input) {
        gain = cfg_.goal_gain_deg_s_per_deg;
        max_rot = cfg_.goal_max_rot_deg_s;
        min_rot = cfg_.goal_min_rot_deg_s;
        deadband = cfg_.goal_centred_deg;
        max_mm_s = min_mm_s = cfg_.goal_creep_mm_s;
        slow_cm = 1.0f;
        turn_only = 180.0f;
    } else {
        gain = cfg_.approach_gain_deg_s_per_deg;
        max_rot = cfg_.approach_max_rot_deg_s;
        min_rot = 0.0f;
        deadband = 0.0f;
        max_mm_s = cfg_.approach_max_mm_s;
        min_mm_s = cfg_.approach_min_mm_s;
        slow_cm = cfg_.approach_slow_cm;
        turn_only = cfg_.approach_turn_only_deg;
    }
    // The bearing to steer to: the target's, or for a ball at a wall a point off it (see config).
    const float aim = goal_input ? t.bearing_deg : t.bearing_deg + ball_aim_off_deg_;
    float rot = clampf(gain * aim, max_rot);
    if (std::fabs(aim) > deadband && std::fabs(rot) < min_rot) rot = aim > 0 ? min_rot : -min_rot;
    float speed = max_mm_s;
    if (slow_cm > 0 && t.distance_cm < slow_cm) {
        const float d = t.distance_cm > 0 ? t.distance_cm : 0.0f;
        speed = min_mm_s + (max_mm_s - min_mm_s) * d / slow_cm;
    }
    if (std::fabs(aim) > turn_only) speed = 0;
    out.trans_mm_s = static_cast<std::int32_t>(std::lround(speed));
    out.rot_deg_s = static_cast<std::int32_t>(std::lround(rot));
}

float Controller::wall_square_aim_deg(const vision::Percept& p) const {
    if (cfg_.wall_square_gain <= 0 || !p.ball.seen || memory_.ball_held || !memory_.wall.seen_now) return 0;
    const float d = p.ball.distance_cm;
    if (d < cfg_.wall_square_min_cm || d > cfg_.wall_square_max_cm) return 0;
    if (memory_.wall.bottom_row < static_cast<float>(p.ball.y0) - cfg_.wall_ball_rows) return 0;  // wall behind, not at it
    // Angle to the wall's normal (+ = the robot must turn left to face the wall square, so the
    // point in front of the ball lies to the right): a pursuit aims toward that point.
    const float angle_deg = memory_.wall.tilt_deg * (d + 10.0f) / cfg_.wall_tilt_scale_cm;
    return clampf(-cfg_.wall_square_gain * angle_deg, cfg_.wall_square_max_deg);
}

// True when this frame shows the same objects as the last one, none of them moved, and at
// least one is in view (a held ball does not count: it moves with the robot).
bool Controller::image_static(const vision::Percept& p) const {
    if (!prev_valid_) return false;
    int compared = 0;
    auto same = [&](const vision::ObjectObservation& a, const vision::ObjectObservation& b, bool skip) {
        if (a.seen != b.seen) return false;
        if (!a.seen || skip) return true;
        ++compared;
        const float da = std::fabs(static_cast<float>(a.area_px - b.area_px));
        const float lim = cfg_.visual_stall_area_frac * static_cast<float>(b.area_px > 0 ? b.area_px : 1);
        return std::fabs(a.cx - b.cx) <= cfg_.visual_stall_px && std::fabs(a.cy - b.cy) <= cfg_.visual_stall_px &&
               (da <= lim || da <= 1.0f);
    };
    const bool ok = same(p.ball, prev_ball_, memory_.ball_held) && same(p.goal, prev_goal_, false) &&
                    same(p.line, prev_line_, false);
    return ok && compared > 0;
}

void Controller::start_manoeuvre(std::int64_t now_us, Side turn_to, bool escape) {
    avoid_start_us_ = now_us;
    avoid_turn_at_us_ = now_us + cfg_.avoid_back_us;
    avoid_end_us_ = avoid_turn_at_us_ + cfg_.avoid_turn_us;
    avoid_rot_deg_s_ = turn_sign(turn_to) * cfg_.avoid_turn_deg_s;
    // Back off, unless this is an escape from being blocked while reversing: then go forward.
    avoid_trans_sign_ = escape && last_trans_mm_s_ < 0 ? 1 : -1;
    avoid_flips_ = 0;
    avoid_keep_rot_ = false;
    escape_ = escape;
    ++(escape ? stats_.stall_escapes : stats_.avoid_triggers);
    // A shot that the manoeuvre interrupts is over: resuming it 1.6 s later, from wherever the
    // robot then points, would not be a shot at the goal.
    if (shot_running(now_us)) shot_end_us_ = shot_kick_end_us_ = now_us;
}

Pose2f Controller::pose_at(std::int64_t t_us) const {
    float dt = static_cast<float>(t_us - odo_.t_us) * 1e-6f;
    dt = dt > 0.3f ? 0.3f : (dt < -0.3f ? -0.3f : dt);  // a stale report is not played far
    Pose2f q{odo_.x_cm, odo_.y_cm, odo_.th_rad};
    const float mid = q.th_rad + 0.5f * odo_w_rad_s_ * dt;
    q.x_cm += odo_v_cm_s_ * dt * std::cos(mid);
    q.y_cm += odo_v_cm_s_ * dt * std::sin(mid);
    q.th_rad += odo_w_rad_s_ * dt;
    return q;
}

namespace {
// Footprint points the guard checks: all, or without the fork tips (a ball about to be taken).
constexpr unsigned kAllPoints = 0x3fu, kNoTips = 0x33u;

// Bearing (deg, + = left) of the odometry-frame point (x, y) seen from pose q.
float bearing_deg_to(const Pose2f& q, float x, float y) {
    const float cs = std::cos(q.th_rad), sn = std::sin(q.th_rad), dx = x - q.x_cm, dy = y - q.y_cm;
    return std::atan2(-sn * dx + cs * dy, cs * dx + sn * dy) * 57.29578f;
}

float approach(float v, float target, float up, float down, float dt) {
    const bool speeding_up = (target >= 0) == (v >= 0) && std::fabs(target) > std::fabs(v);
    const float step = (speeding_up ? up : down) * dt;
    if (target > v) return v + step < target ? v + step : target;
    return v - step > target ? v - step : target;
}
}  // namespace

void Controller::advance(Pose2f& q, float& v, float& w, float vt, float wt, float dt) const {
    const float rot_acc = cfg_.base_rot_accel_deg_s2 * 0.017453293f;
    v = approach(v, vt, cfg_.base_trans_accel_cm_s2, cfg_.base_trans_decel_cm_s2, dt);
    w = approach(w, wt, rot_acc, rot_acc, dt);
    const float mid = q.th_rad + 0.5f * w * dt;
    q.x_cm += v * dt * std::cos(mid);
    q.y_cm += v * dt * std::sin(mid);
    q.th_rad += w * dt;
}

float Controller::command_clearance(std::int32_t trans_mm_s, std::int32_t rot_deg_s, std::int64_t now_us,
                                    bool tips) const {
    const unsigned mask = tips ? kAllPoints : kNoTips;
    Pose2f q = pose_at(now_us);
    float v = odo_v_cm_s_, w = odo_w_rad_s_;
    const float vt = 0.1f * static_cast<float>(trans_mm_s), wt = static_cast<float>(rot_deg_s) * 0.017453293f;
    constexpr float dt = 0.05f;
    const int steps = static_cast<int>(static_cast<float>(cfg_.guard_horizon_us) * 1e-6f / dt + 0.5f);
    float best = wall_map_.clearance(q, footprint_, mask);
    for (int k = 0; k < steps; ++k) {
        advance(q, v, w, vt, wt, dt);
        const float c = wall_map_.clearance(q, footprint_, mask);
        if (c < best) best = c;
    }
    return best;
}

float Controller::clearance_now(std::int64_t now_us, bool tips) const {
    return wall_map_.clearance(pose_at(now_us), footprint_, tips ? kAllPoints : kNoTips);
}

bool Controller::command_unsafe(std::int32_t trans_mm_s, std::int32_t rot_deg_s, std::int64_t now_us, float clear_now,
                                bool tips) const {
    const float c = command_clearance(trans_mm_s, rot_deg_s, now_us, tips);
    return c < cfg_.guard_margin_cm && c < clear_now - 0.3f;
}

void Controller::guard(const vision::Percept& p, std::int64_t now_us, Behaviour& winner, MotionCommand& out) {
    // A ball about to be taken: the fork tips may reach the wall (a ball against it, or in a corner).
    const bool tips = tips_count(p);
    const float clear_now = clearance_now(now_us, tips);
    report_clear_cm_ = clear_now;
    // A flip holds for guard_hold_us while it stays clear (no dithering at the edge of the margin).
    if (now_us < guard_until_us_) {
        if (!command_unsafe(guard_trans_mm_s_, guard_rot_deg_s_, now_us, clear_now, tips)) {
            out.trans_mm_s = guard_trans_mm_s_;
            out.rot_deg_s = guard_rot_deg_s_;
            winner = Behaviour::avoiding;
            guarded_ = true;
            return;
        }
        guard_until_us_ = -1;
    }
    // Only turns (on the spot, creeping, or while backing off) are checked, and only turned the
    // other way: the other replacements tried (a turn the clearer way, a straight back-off, a
    // stop) cost goals and avoided no more walls (docs/experiments.md).
    if (out.rot_deg_s == 0 || out.trans_mm_s > cfg_.guard_forward_mm_s) return;
    // Searches and avoid manoeuvres only: an approach turns toward what it sees.
    const bool search = winner == Behaviour::finding_ball || winner == Behaviour::finding_goal;
    // Near a ball just seen (at a wall, in a corner) the fork has to go where the ball is.
    if (cfg_.guard_skip_ball_cm > 0 && !memory_.ball_held && memory_.ball.last_seen_us >= 0 &&
        now_us - memory_.ball.last_seen_us <= cfg_.guard_skip_ball_us && memory_.ball.distance_cm < cfg_.guard_skip_ball_cm)
        return;
    if (search) {
        const Sighting& target = winner == Behaviour::finding_goal ? memory_.goal : memory_.ball;
        if (cfg_.guard_searches == 0) return;
        if (cfg_.guard_searches == 1 && target.lateral != Side::unknown && search_forced_ == Side::unknown) return;
    } else if (winner != Behaviour::avoiding || !cfg_.guard_manoeuvres) {
        return;
    }
    if (!command_unsafe(out.trans_mm_s, out.rot_deg_s, now_us, clear_now, tips)) return;
    const std::int32_t flipped = -out.rot_deg_s;
    // A turn the guard chose is not turned back for guard_commit_us: two unsafe ways flipped in
    // turn dither (a back-off then never stops turning back and forth).
    if (now_us < guard_commit_until_us_ && (out.rot_deg_s > 0) == guard_commit_left_) return;
    // The other way must keep clear, or at least keep clearer; with the ball held only keep
    // clear (flipping between two unsafe ways with the ball held dithered, backing far).
    if (command_unsafe(out.trans_mm_s, flipped, now_us, clear_now, tips) &&
        (memory_.ball_held || command_clearance(out.trans_mm_s, flipped, now_us, tips) <=
                                  command_clearance(out.trans_mm_s, out.rot_deg_s, now_us, tips)))
        return;  // the other way is no better: leave it to the tree and the stall rules
    guard_commit_until_us_ = now_us + cfg_.guard_commit_us;
    guard_commit_left_ = flipped > 0;
    // A search carries on the way it was turned until it finds its target (the long way round:
    // back the short way it would meet the wall again); so does a back-off that keeps turning.
    // (A back-off that keeps a search's turn hands the search back afterwards: it too goes on
    // the flipped way.)
    search_forced_ = flipped > 0 ? Side::left : Side::right;
    if (avoid_running(now_us) && avoid_keep_rot_) avoid_rot_deg_s_ = static_cast<float>(flipped);
    out.rot_deg_s = flipped;
    winner = Behaviour::avoiding;
    guarded_ = true;
    guard_until_us_ = now_us + cfg_.guard_hold_us;
    guard_trans_mm_s_ = out.trans_mm_s;
    guard_rot_deg_s_ = out.rot_deg_s;
    ++stats_.guard_vetoes;
}

float Controller::braking_clearance(float trans_mm_s, float rot_deg_s, std::int64_t now_us, unsigned mask,
                                    float stop_below) const {
    Pose2f q = pose_at(now_us);
    float v = odo_v_cm_s_, w = odo_w_rad_s_;
    float vt = 0.1f * trans_mm_s, wt = rot_deg_s * 0.017453293f;
    constexpr float dt = 0.04f;
    const float hold_s = static_cast<float>(cfg_.safety_hold_us) * 1e-6f;
    float best = wall_map_.clearance(q, footprint_, mask);
    // At most the hold and 2 s of braking (from the base's top speeds well under that).
    for (int k = 0; k < 60 && best >= stop_below; ++k) {
        if (static_cast<float>(k) * dt >= hold_s) {
            if (vt != 0 || wt != 0) vt = wt = 0;
            else if (v == 0 && w == 0) break;
        }
        advance(q, v, w, vt, wt, dt);
        const float c = wall_map_.clearance(q, footprint_, mask);
        if (c < best) best = c;
    }
    return best;
}

void Controller::safety_filter(const vision::Percept& p, std::int64_t now_us, MotionCommand& out) {
    if (wall_map_.known() == 0) return;
    const unsigned mask = tips_count(p) ? kAllPoints : kNoTips;
    const float now_clear = wall_map_.clearance(pose_at(now_us), footprint_, mask);
    // What keeps clear: the margin; inside it, no more than safety_creep_cm closer a cycle, and
    // never below safety_floor_cm (already below it: no closer than now).
    float need = now_clear < cfg_.safety_margin_cm ? now_clear - cfg_.safety_creep_cm : cfg_.safety_margin_cm - 0.01f;
    if (need < cfg_.safety_floor_cm) need = now_clear < cfg_.safety_floor_cm ? now_clear - 0.01f : cfg_.safety_floor_cm;
    const float vd = static_cast<float>(out.trans_mm_s), wd = static_cast<float>(out.rot_deg_s);
    if (braking_clearance(vd, wd, now_us, mask, need) >= need) return;
    // The candidates, nearest to what was wanted first; standing still (when motion was
    // wanted) late: a robot the filter holds still is stuck.
    const float b = cfg_.safety_back_mm_s, t = cfg_.safety_turn_deg_s;
    const float vs[7] = {vd, 0.5f * vd, 0.0f, 0.5f * b, b, -0.5f * b, -b};
    const float ws[6] = {wd, 0.5f * wd, 0.0f, -wd, t, -t};
    const bool wants_motion = vd != 0 || wd != 0;
    struct Candidate {
        float v, w, cost;
    };
    Candidate cand[7 * 6];
    int n = 0;
    for (float v : vs) {
        for (float w : ws) {
            if (v == vd && w == wd) continue;
            const float cost = std::fabs(v - vd) / 100.0f + std::fabs(w - wd) / 30.0f +
                               (wants_motion && v == 0 && w == 0 ? 4.0f : 0.0f);
            int i = n++;  // insertion sort, stable: equal costs keep their order
            while (i > 0 && cand[i - 1].cost > cost) {
                cand[i] = cand[i - 1];
                --i;
            }
            cand[i] = {v, w, cost};
        }
    }
    int pick = -1;
    for (int i = 0; i < n && pick < 0; ++i)
        if (braking_clearance(cand[i].v, cand[i].w, now_us, mask, need) >= need) pick = i;
    float bv = 0, bw = 0;
    if (pick >= 0) {
        bv = cand[pick].v;
        bw = cand[pick].w;
    } else {
        // None keeps clear: the clearest (the command itself if nothing is clearer).
        ++stats_.filter_no_safe;
        float clearest = braking_clearance(vd, wd, now_us, mask);
        bv = vd;
        bw = wd;
        for (int i = 0; i < n; ++i) {
            const float c = braking_clearance(cand[i].v, cand[i].w, now_us, mask);
            if (c > clearest) {
                clearest = c;
                bv = cand[i].v;
                bw = cand[i].w;
            }
        }
        if (bv == vd && bw == wd) return;
    }
    out.trans_mm_s = static_cast<std::int32_t>(std::lround(bv));
    out.rot_deg_s = static_cast<std::int32_t>(std::lround(bw));
    filtered_ = true;
    ++stats_.filter_changes;
}

void Controller::update_mouth(const vision::Percept& p, const Pose2f& f) {
    // The goal's bearing from the camera, where it meets a seen wall: the mouth.
    const float a = f.th_rad + p.goal.bearing_deg * 0.017453293f;
    const float dx = std::cos(a), dy = std::sin(a);
    const float ox = f.x_cm + cfg_.camera_x_cm * std::cos(f.th_rad), oy = f.y_cm + cfg_.camera_x_cm * std::sin(f.th_rad);
    float t = 0;
    const int i = wall_map_.ray_hit(ox, oy, dx, dy, t);
    if (i < 0 || !p.goal.range_ok) return;
    const WallLine& L = wall_map_.line(i);
    // Only where the ray meets a wall about as far as vision puts the goal (a ray that grazes a
    // side wall seen, the goal's own wall not yet seen, meets it far away). Vision's goal distance
    // is to the bottom of what it sees of the goal, inside the goal box: 0-25 cm beyond the mouth
    // and more the more obliquely it is seen.
    const float beyond = p.goal.distance_cm - t;
    // And not where it grazes the wall (60 deg or more off its normal): small errors of the
    // wall's angle move that point far along it.
    const bool steep = -(L.nx * dx + L.ny * dy) > 0.5f;
    if (steep && beyond > -15.0f && beyond < 0.25f * p.goal.distance_cm + 30.0f)
        wall_map_.set_mouth(ox + t * dx, oy + t * dy, L.nx, L.ny, cfg_.goal_mouth_half_cm);
}

bool Controller::tips_count(const vision::Percept& p) const {
    return !(p.ball.seen && !memory_.ball_held && p.ball.distance_cm < cfg_.guard_ball_cm &&
             std::fabs(p.ball.bearing_deg) <= cfg_.guard_ball_deg);
}

void Controller::update_via(const vision::Percept& p, std::int64_t now_us) {
    if (cfg_.via_out_cm <= 0 || !cfg_.wall_guard || !odo_.valid || memory_.ball_held) {
        via_active_ = false;
        return;
    }
    const Pose2f q = pose_at(now_us);
    const float cs = std::cos(q.th_rad), sn = std::sin(q.th_rad);
    // The ball in the odometry frame, from this percept.
    float bx = 0, by = 0;
    const bool ball = p.ball.seen && p.ball.range_ok;
    if (ball) {
        const Pose2f f = pose_at(p.t_us);
        const float b = p.ball.bearing_deg * 0.017453293f;
        const float rx = cfg_.camera_x_cm + p.ball.distance_cm * std::cos(b), ry = p.ball.distance_cm * std::sin(b);
        bx = f.x_cm + std::cos(f.th_rad) * rx - std::sin(f.th_rad) * ry;
        by = f.y_cm + std::sin(f.th_rad) * rx + std::cos(f.th_rad) * ry;
    }
    if (via_active_) {
        if (now_us - via_since_us_ > cfg_.via_timeout_us ||
            (ball && std::hypot(bx - via_ball_x_, by - via_ball_y_) > 20.0f)) {
            via_active_ = false;
            via_done_us_ = now_us;  // given up: not again for this ball for a while
        }
    }
    // Once handed over, not again for the same ball for a while: the approach from the point
    // must not be called back out to it when it drifts a little off the way in.
    const bool recent = via_done_us_ >= 0 && now_us - via_done_us_ < cfg_.via_timeout_us &&
                        std::hypot(bx - via_ball_x_, by - via_ball_y_) < 20.0f;
    if (!via_active_ && ball && !recent) {
        const float r = std::hypot(bx - q.x_cm, by - q.y_cm);
        int wall = -1;
        float dmin = 1e9f;
        for (int i = 0; i < wall_map_.size(); ++i) {
            const WallLine& L = wall_map_.line(i);
            const float d = L.nx * bx + L.ny * by - L.c;
            if (d < dmin) {
                dmin = d;
                wall = i;
            }
        }
        if (wall >= 0 && dmin < cfg_.via_wall_cm && r > cfg_.via_min_cm && r < cfg_.via_max_cm) {
            const WallLine& L = wall_map_.line(wall);
            // The way in: square to the wall; in a corner (a second wall near the ball), along
            // the corner's bisector, where a ball 15 cm from both walls leaves the fork tips
            // ~5 cm and the bumper ~9 cm of room.
            float nx = L.nx, ny = L.ny;
            bool corner = false;
            for (int i = 0; i < wall_map_.size(); ++i) {
                const WallLine& o = wall_map_.line(i);
                if (i != wall && o.nx * L.nx + o.ny * L.ny < 0.7f && o.nx * bx + o.ny * by - o.c < cfg_.via_wall_cm + 20.0f) {
                    corner = true;
                    const float mx = L.nx + o.nx, my = L.ny + o.ny, mn = std::hypot(mx, my);
                    if (mn > 1e-3f) {
                        nx = mx / mn;
                        ny = my / mn;
                    }
                }
            }
            const float facing = -(cs * nx + sn * ny);  // cos of the angle to the way in
            const float angle_deg = std::acos(facing > 1 ? 1.0f : (facing < -1 ? -1.0f : facing)) * 57.29578f;
            const float vx = bx + nx * cfg_.via_out_cm, vy = by + ny * cfg_.via_out_cm;
            bool room = true;
            for (int i = 0; i < wall_map_.size(); ++i) {
                const WallLine& o = wall_map_.line(i);
                if (o.nx * vx + o.ny * vy - o.c < cfg_.via_clear_cm) room = false;
            }
            const float limit_deg = corner ? cfg_.via_corner_angle_deg : cfg_.via_angle_deg;
            if (room && limit_deg > 0 && angle_deg > limit_deg) {
                via_active_ = true;
                via_phase_ = 0;
                via_since_us_ = now_us;
                via_x_ = vx;
                via_y_ = vy;
                via_ball_x_ = bx;
                via_ball_y_ = by;
            }
        }
    }
    if (!via_active_) return;
    // The point is reached, or the avoid layer had to step in on the way (a wall ahead): face
    // the ball from here.
    if (via_phase_ == 0 && (std::hypot(via_x_ - q.x_cm, via_y_ - q.y_cm) < cfg_.via_reach_cm || avoid_running(now_us)))
        via_phase_ = 1;
    if (via_phase_ == 1) {
        if (std::fabs(bearing_deg_to(q, via_ball_x_, via_ball_y_)) < 10.0f && p.ball.seen) {  // the normal approach takes over
            via_active_ = false;
            via_done_us_ = now_us;
        }
    }
}

void Controller::command_via(std::int64_t now_us, MotionCommand& out) const {
    const Pose2f q = pose_at(now_us);
    const float tx = via_phase_ == 0 ? via_x_ : via_ball_x_, ty = via_phase_ == 0 ? via_y_ : via_ball_y_;
    const float bearing = bearing_deg_to(q, tx, ty);
    const float dist = std::hypot(tx - q.x_cm, ty - q.y_cm);
    const float rot = clampf(cfg_.approach_gain_deg_s_per_deg * bearing, cfg_.approach_max_rot_deg_s);
    float speed = 0;
    if (via_phase_ == 0 && std::fabs(bearing) <= cfg_.approach_turn_only_deg) {
        speed = 100.0f + 3.0f * dist;
        if (speed > cfg_.via_speed_mm_s) speed = cfg_.via_speed_mm_s;
    }
    out.trans_mm_s = static_cast<std::int32_t>(std::lround(speed));
    out.rot_deg_s = static_cast<std::int32_t>(std::lround(rot));
}

MotionCommand Controller::step(const vision::Percept& p, std::int64_t now_us, bool base_stalled) {
    return step_impl(p, now_us, base_stalled, nullptr);
}

MotionCommand Controller::step(const vision::Percept& p, std::int64_t now_us, bool base_stalled, const Odometry& odo) {
    return step_impl(p, now_us, base_stalled, &odo);
}

MotionCommand Controller::step_impl(const vision::Percept& p, std::int64_t now_us, bool base_stalled,
                                    const Odometry* odo) {
    if (first_step_us_ < 0) first_step_us_ = now_us;
    memory_.update(p, now_us, cfg_);
    // ---- odometry: the velocity from the last two reports; the walls seen into the map ----
    if (odo && odo->valid) {
        if (odo_.valid && odo->t_us > odo_.t_us) {
            const float dt = static_cast<float>(odo->t_us - odo_.t_us) * 1e-6f;
            const float dx = odo->x_cm - odo_.x_cm, dy = odo->y_cm - odo_.y_cm;
            float dth = odo->th_rad - odo_.th_rad;
            dth = std::remainder(dth, 6.2831853f);
            odo_v_cm_s_ = (dx * std::cos(odo_.th_rad) + dy * std::sin(odo_.th_rad)) / dt;
            odo_w_rad_s_ = dth / dt;
            odo_ = *odo;
        } else if (!odo_.valid || odo->t_us < odo_.t_us) {
            // The first report, or one from before the last (a restarted base): start over.
            odo_ = *odo;
            odo_v_cm_s_ = odo_w_rad_s_ = 0;
            wall_map_.reset();
        }
    }
    const bool guarding = cfg_.wall_guard && odo_.valid;
    if (guarding) {
        const Pose2f frame_pose = pose_at(p.t_us);
        wall_map_.update(p.wall, frame_pose, now_us, cfg_.wall_map);
        if (p.goal.seen && cfg_.goal_mouth_half_cm > 0) update_mouth(p, frame_pose);
        if (cfg_.field_length_cm > 0 && cfg_.field_width_cm > 0)
            wall_map_.infer_field(cfg_.field_length_cm, cfg_.field_width_cm, cfg_.field_slack_cm, pose_at(now_us));
    }
    update_via(p, now_us);
    guarded_ = false;
    report_clear_cm_ = 1e9f;
    ArbiterReport r;
    r.t_us = p.t_us;
    r.shot_long = report_.shot_long;

    // ---- wheel stalls while commanded to move: how long they have lasted ----
    const bool moving = last_trans_mm_s_ != 0 || last_rot_deg_s_ != 0;
    if (base_stalled && moving && cfg_.stall_escape_after_us > 0) {
        if (stalled_since_us_ < 0) stalled_since_us_ = now_us;
    } else {
        stalled_since_us_ = -1;
    }
    bool stall_due = stalled_since_us_ >= 0 && now_us - stalled_since_us_ >= cfg_.stall_escape_after_us;
    // The camera's view of it: commanded to move, and nothing in view moves.
    const bool commanded = std::abs(wanted_rot_deg_s_) >= 5 || std::abs(wanted_trans_mm_s_) >= 30;
    if (cfg_.visual_stall_us > 0 && commanded && image_static(p)) {
        if (static_since_us_ < 0) static_since_us_ = last_step_us_;  // unchanged since then
        if (now_us - static_since_us_ >= cfg_.visual_stall_us) {
            if (!stall_due) ++stats_.visual_stalls;
            stall_due = true;
        }
    } else {
        static_since_us_ = -1;
    }
    // The comparison frame is the first of the still run, not the previous frame: backing away
    // from a wall moves its line by under a pixel a frame, which is no stall.
    if (static_since_us_ < 0 || stall_due) {
        prev_ball_ = p.ball;
        prev_goal_ = p.goal;
        prev_line_ = p.line;
        prev_valid_ = true;
    }
    if (stall_due) {
        stalled_since_us_ = -1;
        static_since_us_ = -1;
        // A short back-off that keeps turning (avoid_turning_back_us) and is blocked is no
        // manoeuvre to flip: the robot is jammed, so a full escape starts as from any behaviour.
        if (!avoid_running(now_us) || avoid_keep_rot_) {
            // Blocked while turning: turn the other way; else toward the current target's side.
            Side turn_to = Side::unknown;
            if (wanted_rot_deg_s_ != 0) turn_to = wanted_rot_deg_s_ > 0 ? Side::right : Side::left;
            if (turn_to == Side::unknown) turn_to = (memory_.ball_held ? memory_.goal : memory_.ball).lateral;
            if (turn_to == Side::unknown) turn_to = rng_.next_side();
            start_manoeuvre(now_us, turn_to, true);
        } else if (now_us < avoid_turn_at_us_ && !(avoid_flips_ & 1)) {
            // Blocked in the straight phase: go the other way for the whole phase, once.
            avoid_trans_sign_ = -avoid_trans_sign_;
            avoid_flips_ |= 1;
            avoid_turn_at_us_ = now_us + cfg_.avoid_back_us;
            avoid_end_us_ = avoid_turn_at_us_ + cfg_.avoid_turn_us;
        } else if (now_us < avoid_turn_at_us_) {
            avoid_end_us_ = now_us + cfg_.avoid_turn_us;  // both ways blocked: turn now
            avoid_turn_at_us_ = now_us;
        } else if (!(avoid_flips_ & 2)) {
            avoid_rot_deg_s_ = -avoid_rot_deg_s_;  // the turn is blocked: the other way, once
            avoid_flips_ |= 2;
            avoid_end_us_ = now_us + cfg_.avoid_turn_us;
        } else {
            avoid_end_us_ = now_us;  // nothing moves: give the behaviours back their turn
        }
    }

    // ---- avoiding (horizontal layer): the tree on the line region, then a timed manoeuvre ----
    ball_aim_off_deg_ = wall_square_aim_deg(p);
    // Ball first: the approach's aim (the ball, or a point beside a ball at a wall) is ahead.
    const bool ball_first = cfg_.avoid_ball_ahead_cm > 0 && !memory_.ball_held && p.ball.seen &&
                            p.ball.distance_cm <= cfg_.avoid_ball_ahead_cm &&
                            std::fabs(p.ball.bearing_deg + ball_aim_off_deg_) <= cfg_.avoid_ball_ahead_deg;
    // The turn the manoeuvre takes after a collision answer: away from the wall.
    Side collision_away = Side::unknown;
    bool collision = false;
    if (p.line_seen && tree_ && !avoid_running(now_us) && !ball_first) {
        double x[kLineAttributeCount];
        line_feature_values(p.line_features, x);
        const int c = tree_->classify(x);
        ++stats_.tree_queries;
        if (c < 0) ++stats_.tree_missing;
        r.tree_class = static_cast<std::int8_t>(c);
        if (c == collision_class_) {
            collision = true;
            Side away = Side::unknown;
            // The band is thickest where the wall is nearest: its inner circle's column says
            // which side that is; turn away from it.
            const float mid_x = 0.5f * static_cast<float>(vision::kWorkWidth - 1);
            if (cfg_.avoid_near_side_px > 0 && !memory_.ball_held && std::fabs(p.line_features.ic_col - mid_x) > cfg_.avoid_near_side_px)
                away = p.line_features.ic_col < mid_x ? Side::right : Side::left;
            if (away == Side::unknown && p.line.seen && std::fabs(p.line.bearing_deg) > cfg_.avoid_line_side_deg)
                away = p.line.bearing_deg > 0 ? Side::right : Side::left;  // turn away from it
            if (away == Side::unknown) {
                const Sighting& target = memory_.ball_held ? memory_.goal : memory_.ball;
                away = target.lateral;
            }
            if (away == Side::unknown) away = rng_.next_side();
            collision_away = away;
        }
    }
    // The tree's label means "driving straight on meets a wall": with avoid_min_forward_mm_s > 0
    // it only takes over when the level below drives forward at least that fast (decided once
    // that level's command is known, below); a shot about to start always drives forward.
    const bool forward_gate = cfg_.avoid_min_forward_mm_s > 0;
    const bool shot_due = !shot_running(now_us) && memory_.ball_held && memory_.goal.seen_now &&
                          std::fabs(memory_.goal.bearing_deg) <= cfg_.goal_centred_deg;
    if (collision && (!forward_gate || shot_due)) {
        start_manoeuvre(now_us, collision_away, false);
        collision = false;
    }

    // ---- perceptual conditions of each level ----
    const bool held = memory_.ball_held;
    const bool goal_seen = memory_.goal.seen_now;
    const bool goal_centred = goal_seen && std::fabs(memory_.goal.bearing_deg) <= cfg_.goal_centred_deg;
    bool avoiding = avoid_running(now_us);
    if (!avoiding && !shot_running(now_us) && held && goal_centred) {
        // Start a shot: its length and speed from the goal distance, fixed for the whole shot.
        const bool long_shot = memory_.goal.distance_cm > cfg_.short_shot_max_goal_cm;
        shot_start_us_ = now_us;
        shot_kick_end_us_ = now_us + (long_shot ? cfg_.long_shot_us : cfg_.short_shot_us);
        shot_end_us_ = shot_kick_end_us_ + cfg_.shot_brake_us;
        shot_mm_s_ = long_shot ? cfg_.long_shot_mm_s : cfg_.short_shot_mm_s;
        shot_goal_cm_ = memory_.goal.distance_cm;
        r.shot_long = long_shot;
        ++(long_shot ? stats_.long_shots : stats_.short_shots);
        memory_.release();
    }
    // The kick ends once the goal looks shot_release_fraction of its starting distance away.
    if (shot_running(now_us) && now_us < shot_kick_end_us_ && goal_seen && cfg_.shot_release_fraction > 0 &&
        memory_.goal.distance_cm <= cfg_.shot_release_fraction * shot_goal_cm_) {
        shot_kick_end_us_ = now_us;
        shot_end_us_ = now_us + cfg_.shot_brake_us;
    }
    std::uint8_t active = bit(Behaviour::finding_ball);  // the bottom level always has an output
    if ((memory_.ball.seen_now || via_active_) && !memory_.ball_held) active |= bit(Behaviour::approaching_ball);
    if (memory_.ball_held && !goal_seen) active |= bit(Behaviour::finding_goal);
    if (memory_.ball_held && goal_seen && !goal_centred) active |= bit(Behaviour::approaching_goal);
    if (shot_running(now_us)) active |= bit(Behaviour::shooting);
    if (avoiding) active |= bit(Behaviour::avoiding);

    std::uint8_t suppressed = 0, inhibited = 0;
    Behaviour winner = Behaviour::none;
    MotionCommand out;
    out.t_us = p.t_us;
    // Twice at most: the second time when the forward gate lets a collision answer take over.
    for (int pass = 0; pass < 2; ++pass) {
        // ---- the wiring: suppressions (inputs) and inhibitions (outputs) of active levels ----
        suppressed = inhibited = 0;
        for (const Wire& w : kWiring) {
            if (!(active & bit(w.from))) continue;
            (w.link == Link::suppress ? suppressed : inhibited) |= bit(w.to);
        }
        // The winner: the highest active level whose output is neither blocked nor taken over.
        winner = Behaviour::none;
        for (int b = kBehaviourCount - 1; b > 0; --b) {
            const Behaviour beh = static_cast<Behaviour>(b);
            if ((active & bit(beh)) && !(inhibited & bit(beh)) && !(suppressed & bit(beh))) {
                winner = beh;
                break;
            }
        }

        switch (winner) {
            case Behaviour::finding_ball:
                command_search(memory_.ball.side, memory_.ball.lateral, cfg_.ball_search_rot_deg_s, false, now_us, out);
                break;
            case Behaviour::finding_goal:  // runs the search module on its suppressing input
                command_search(memory_.goal.side, memory_.goal.lateral, cfg_.goal_search_rot_deg_s, true, now_us, out);
                break;
            case Behaviour::approaching_ball:
                if (via_active_) {
                    command_via(now_us, out);
                    // A way round that would itself bring the outline to a wall (turning on the
                    // spot right beside one) is given up: the plain approach is no worse.
                    const bool tips = !(p.ball.seen && p.ball.distance_cm < cfg_.guard_ball_cm);
                    const float clear_now = clearance_now(now_us, tips);
                    const auto back = static_cast<std::int32_t>(-std::lround(cfg_.avoid_back_mm_s));
                    if (command_unsafe(out.trans_mm_s, out.rot_deg_s, now_us, clear_now, tips) && cfg_.via_back_off &&
                        !command_unsafe(back, 0, now_us, clear_now, tips)) {
                        // No room to turn here: back straight off (along the wall) until there is.
                        out.trans_mm_s = back;
                        out.rot_deg_s = 0;
                    } else if (command_unsafe(out.trans_mm_s, out.rot_deg_s, now_us, clear_now, tips)) {
                        via_active_ = false;
                        via_done_us_ = now_us;
                        if (memory_.ball.seen_now) {
                            command_servo(false, out);
                        } else {
                            out.trans_mm_s = 0;  // the ball is not in view: stop this cycle, the search takes over
                            out.rot_deg_s = 0;
                        }
                    }
                } else {
                    command_servo(false, out);
                }
                break;
            case Behaviour::approaching_goal: command_servo(true, out); break;  // on its suppressing input
            case Behaviour::shooting:
                out.trans_mm_s = static_cast<std::int32_t>(
                    std::lround(now_us < shot_kick_end_us_ ? shot_mm_s_ : cfg_.shot_brake_mm_s));
                out.rot_deg_s = 0;
                break;
            case Behaviour::avoiding:
                if (now_us < avoid_turn_at_us_) {
                    out.trans_mm_s = static_cast<std::int32_t>(std::lround(avoid_trans_sign_ * cfg_.avoid_back_mm_s));
                    // Driving forward out of a jam, curve gently toward the turn side: alongside a
                    // wall neither turn on the spot fits, a wide arc away from it does.
                    out.rot_deg_s = avoid_keep_rot_ ? static_cast<std::int32_t>(std::lround(avoid_rot_deg_s_))
                                    : avoid_trans_sign_ > 0 && avoid_rot_deg_s_ != 0
                                        ? static_cast<std::int32_t>(std::lround(avoid_rot_deg_s_ > 0 ? cfg_.avoid_arc_deg_s
                                                                                                     : -cfg_.avoid_arc_deg_s))
                                        : 0;
                } else {
                    out.trans_mm_s = 0;
                    out.rot_deg_s = static_cast<std::int32_t>(std::lround(avoid_rot_deg_s_));
                }
                break;
            case Behaviour::none:
            case Behaviour::count: break;
        }
        if (!collision || winner == Behaviour::avoiding) break;
        const bool forward = static_cast<float>(out.trans_mm_s) >= cfg_.avoid_min_forward_mm_s;
        if (!forward && cfg_.avoid_turning_back_us <= 0) break;
        // The level below drives forward into what the tree calls a collision: avoid takes over.
        start_manoeuvre(now_us, collision_away, false);
        if (!forward) {
            // Turning (on the spot) toward a wall: only a short back-off that keeps the turn going,
            // so the fork's sweep clears the wall; the level below then carries on.
            avoid_turn_at_us_ = avoid_end_us_ = now_us + cfg_.avoid_turning_back_us;
            avoid_rot_deg_s_ = static_cast<float>(out.rot_deg_s);
            const bool toward_wall = p.line.seen && std::fabs(p.line.bearing_deg) > cfg_.avoid_line_side_deg &&
                                     (p.line.bearing_deg > 0) == (out.rot_deg_s > 0);
            if (toward_wall && cfg_.avoid_toward_wall_back == 1) avoid_rot_deg_s_ = 0;
            if (toward_wall && cfg_.avoid_toward_wall_back == 2) avoid_rot_deg_s_ = -avoid_rot_deg_s_;
            avoid_keep_rot_ = true;
        }
        collision = false;
        avoiding = true;
        active |= bit(Behaviour::avoiding);
    }
    // A search interrupted by the avoid layer keeps its source and, where it had to draw a
    // random side, continues on the side the manoeuvre turned to (away from the wall).
    if (winner == Behaviour::avoiding) {
        if (avoid_rot_deg_s_ != 0) search_drawn_ = avoid_rot_deg_s_ > 0 ? Side::left : Side::right;
    } else if (winner != Behaviour::finding_ball && winner != Behaviour::finding_goal) {
        search_source_ = -1;
        search_forced_ = Side::unknown;
    }
    out.trans_mm_s = static_cast<std::int32_t>(clampf(static_cast<float>(out.trans_mm_s), cfg_.max_trans_mm_s));
    out.rot_deg_s = static_cast<std::int32_t>(clampf(static_cast<float>(out.rot_deg_s), cfg_.max_rot_deg_s));
    if (memory_.ball_held && winner != Behaviour::shooting)
        out.rot_deg_s = static_cast<std::int32_t>(clampf(static_cast<float>(out.rot_deg_s), cfg_.hold_max_rot_deg_s));
    // Carrying the ball, the speed comes down no faster than the fork's lip can hold it (the
    // shot's stop and the avoid manoeuvre are meant to be abrupt).
    if (memory_.ball_held && winner != Behaviour::shooting && winner != Behaviour::avoiding &&
        last_step_us_ >= 0 && last_trans_mm_s_ > 0) {
        const double dt_s = static_cast<double>(now_us - last_step_us_) * 1e-6;
        const auto floor_mm_s = static_cast<std::int32_t>(
            std::ceil(last_trans_mm_s_ - cfg_.hold_decel_mm_s2 * dt_s));
        if (out.trans_mm_s < floor_mm_s) out.trans_mm_s = floor_mm_s;
    }
    // ---- the wall guard: the final command against the walls seen so far ----
    if (guarding && winner != Behaviour::shooting) {
        guard(p, now_us, winner, out);
        if (guarded_) active |= bit(Behaviour::avoiding);
    }
    filtered_ = false;
    wanted_trans_mm_s_ = out.trans_mm_s;
    wanted_rot_deg_s_ = out.rot_deg_s;
    if (guarding && cfg_.safety_filter && winner != Behaviour::shooting) safety_filter(p, now_us, out);
    last_step_us_ = now_us;
    last_trans_mm_s_ = out.trans_mm_s;
    last_rot_deg_s_ = out.rot_deg_s;
    out.active = winner;

    r.stall_escape = avoiding && escape_;
    r.guarded = guarded_;
    r.filtered = filtered_;
    r.via = static_cast<std::int8_t>(via_active_ ? via_phase_ : -1);
    r.clearance_cm = report_clear_cm_;
    r.winner = winner;
    r.active = active;
    r.suppressed = suppressed;
    r.inhibited = inhibited;
    report_ = r;
    ++stats_.cycles;
    ++stats_.cycles_in[static_cast<int>(winner)];
    return out;
}

}  // namespace behaviors
