// Avoiding: the tree's collision answer, the forward gate, the manoeuvre and its answer to stalls.
#include "behaviors/avoiding.hpp"

#include <cmath>

#include "behaviors/line_schema.hpp"
#include "vision/image.hpp"

namespace behaviors {

namespace {
float turn_sign(Side s) { return s == Side::left ? 1.0f : -1.0f; }
}  // namespace

bool Avoiding::init(const AvoidingConfig& cfg, const J48Tree& tree, std::string& error) {
    if (tree.empty()) {
        error = "behaviors: the avoid tree is not loaded";
        return false;
    }
    if (tree.attribute_count() != kLineAttributeCount) {
        error = "behaviors: the avoid tree was not read with the line-feature schema";
        return false;
    }
    const int c = tree.class_index(cfg.avoid_collision_label);
    if (c < 0) {
        error = "behaviors: the avoid tree has no class '" + cfg.avoid_collision_label + "' (avoid_collision_label)";
        return false;
    }
    cfg_ = cfg;
    tree_ = &tree;
    collision_class_ = c;
    reset();
    return true;
}

void Avoiding::reset() {
    start_us_ = turn_at_us_ = end_us_ = -1;
    rot_deg_s_ = 0;
    trans_sign_ = -1;
    flips_ = 0;
    keep_rot_ = false;
    escape_ = false;
    stats_ = AvoidingStats{};
}

bool Avoiding::ball_first(const vision::Percept& p, const Memory& m, float aim_off_deg) const {
    return cfg_.avoid_ball_ahead_cm > 0 && !m.ball_held && p.ball.seen && p.ball.distance_cm <= cfg_.avoid_ball_ahead_cm &&
           std::fabs(p.ball.bearing_deg + aim_off_deg) <= cfg_.avoid_ball_ahead_deg;
}

Collision Avoiding::ask(const vision::Percept& p, const Memory& m, bool ball_first, SideRng& rng, std::int64_t now_us) {
    Collision col;
    if (!p.line_seen || !tree_ || running(now_us) || ball_first) return col;
    double x[kLineAttributeCount];
    line_feature_values(p.line_features, x);
    const int c = tree_->classify(x);
    ++stats_.tree_queries;
    if (c < 0) ++stats_.tree_missing;
    col.tree_class = static_cast<std::int8_t>(c);
    if (c != collision_class_) return col;
    col.ahead = true;
    Side away = Side::unknown;
    // The band is thickest where the wall is nearest: its inner circle's column says which side
    // that is; turn away from it.
    const float mid_x = 0.5f * static_cast<float>(vision::kWorkWidth - 1);
    if (cfg_.avoid_near_side_px > 0 && !m.ball_held && std::fabs(p.line_features.ic_col - mid_x) > cfg_.avoid_near_side_px)
        away = p.line_features.ic_col < mid_x ? Side::right : Side::left;
    if (away == Side::unknown && p.line.seen && std::fabs(p.line.bearing_deg) > cfg_.avoid_line_side_deg)
        away = p.line.bearing_deg > 0 ? Side::right : Side::left;  // turn away from it
    if (away == Side::unknown) away = (m.ball_held ? m.goal : m.ball).lateral;
    if (away == Side::unknown) away = rng.next_side();
    col.away = away;
    return col;
}

void Avoiding::start(std::int64_t now_us, Side turn_to, bool escape, std::int32_t last_trans_mm_s) {
    start_us_ = now_us;
    turn_at_us_ = now_us + cfg_.avoid_back_us;
    end_us_ = turn_at_us_ + cfg_.avoid_turn_us;
    rot_deg_s_ = turn_sign(turn_to) * cfg_.avoid_turn_deg_s;
    // Back off, unless this is an escape from being blocked while reversing: then go forward.
    trans_sign_ = escape && last_trans_mm_s < 0 ? 1 : -1;
    flips_ = 0;
    keep_rot_ = false;
    escape_ = escape;
    ++(escape ? stats_.stall_escapes : stats_.avoid_triggers);
}

bool Avoiding::take_over(const Collision& c, const vision::Percept& p, const MotionCommand& lower_cmd,
                         std::int32_t last_trans_mm_s, std::int64_t now_us) {
    const bool forward = static_cast<float>(lower_cmd.trans_mm_s) >= cfg_.avoid_min_forward_mm_s;
    if (!forward && cfg_.avoid_turning_back_us <= 0) return false;
    // The level below drives forward into what the tree calls a collision: avoid takes over.
    start(now_us, c.away, false, last_trans_mm_s);
    if (!forward) {
        // Turning (on the spot) toward a wall: only a short back-off that keeps the turn going,
        // so the fork's sweep clears the wall; the level below then carries on.
        turn_at_us_ = end_us_ = now_us + cfg_.avoid_turning_back_us;
        rot_deg_s_ = static_cast<float>(lower_cmd.rot_deg_s);
        const bool toward_wall = p.line.seen && std::fabs(p.line.bearing_deg) > cfg_.avoid_line_side_deg &&
                                 (p.line.bearing_deg > 0) == (lower_cmd.rot_deg_s > 0);
        if (toward_wall && cfg_.avoid_toward_wall_back == 1) rot_deg_s_ = 0;
        if (toward_wall && cfg_.avoid_toward_wall_back == 2) rot_deg_s_ = -rot_deg_s_;
        keep_rot_ = true;
    }
    return true;
}

bool Avoiding::on_stall(std::int64_t now_us, std::int32_t wanted_rot_deg_s, const Memory& m, SideRng& rng,
                        std::int32_t last_trans_mm_s) {
    // A short back-off that keeps turning (avoid_turning_back_us) and is blocked is no
    // manoeuvre to flip: the robot is jammed, so a full escape starts as from any behaviour.
    if (!running(now_us) || keep_rot_) {
        // Blocked while turning: turn the other way; else toward the current target's side.
        Side turn_to = Side::unknown;
        if (wanted_rot_deg_s != 0) turn_to = wanted_rot_deg_s > 0 ? Side::right : Side::left;
        if (turn_to == Side::unknown) turn_to = (m.ball_held ? m.goal : m.ball).lateral;
        if (turn_to == Side::unknown) turn_to = rng.next_side();
        start(now_us, turn_to, true, last_trans_mm_s);
        return true;
    }
    if (now_us < turn_at_us_ && !(flips_ & 1)) {
        // Blocked in the straight phase: go the other way for the whole phase, once.
        trans_sign_ = -trans_sign_;
        flips_ |= 1;
        turn_at_us_ = now_us + cfg_.avoid_back_us;
        end_us_ = turn_at_us_ + cfg_.avoid_turn_us;
    } else if (now_us < turn_at_us_) {
        end_us_ = now_us + cfg_.avoid_turn_us;  // both ways blocked: turn now
        turn_at_us_ = now_us;
    } else if (!(flips_ & 2)) {
        rot_deg_s_ = -rot_deg_s_;  // the turn is blocked: the other way, once
        flips_ |= 2;
        end_us_ = now_us + cfg_.avoid_turn_us;
    } else {
        end_us_ = now_us;  // nothing moves: give the behaviours back their turn
    }
    return false;
}

void Avoiding::follow_flip(std::int64_t now_us, std::int32_t rot_deg_s) {
    if (running(now_us) && keep_rot_) rot_deg_s_ = static_cast<float>(rot_deg_s);
}

MotionCommand Avoiding::command(std::int64_t now_us) const {
    MotionCommand out;
    if (now_us < turn_at_us_) {
        out.trans_mm_s = static_cast<std::int32_t>(std::lround(trans_sign_ * cfg_.avoid_back_mm_s));
        // Driving forward out of a jam, curve gently toward the turn side: alongside a wall
        // neither turn on the spot fits, a wide arc away from it does.
        out.rot_deg_s = keep_rot_ ? static_cast<std::int32_t>(std::lround(rot_deg_s_))
                        : trans_sign_ > 0 && rot_deg_s_ != 0
                            ? static_cast<std::int32_t>(std::lround(rot_deg_s_ > 0 ? cfg_.avoid_arc_deg_s
                                                                                  : -cfg_.avoid_arc_deg_s))
                            : 0;
    } else {
        out.trans_mm_s = 0;
        out.rot_deg_s = static_cast<std::int32_t>(std::lround(rot_deg_s_));
    }
    return out;
}

}  // namespace behaviors
