// The wall guard: turns checked against the walls seen so far, flipped when the other way is clear.
#include "behaviors/geometry/guard.hpp"

#include <cmath>

namespace behaviors {

bool tips_count(const vision::Percept& p, const Memory& m, const GuardConfig& cfg) {
    return !(p.ball.seen && !m.ball_held && p.ball.distance_cm < cfg.guard_ball_cm &&
             std::fabs(p.ball.bearing_deg) <= cfg.guard_ball_deg);
}

void WallGuard::reset() {
    until_us_ = -1;
    trans_mm_s_ = rot_deg_s_ = 0;
    commit_until_us_ = -1;
    commit_left_ = false;
    vetoes_ = 0;
}

GuardVerdict WallGuard::check(const Playback& pb, const GuardConfig& cfg, const vision::Percept& p, const Memory& m,
                              bool search_forced, std::int64_t now_us, Behaviour& winner, MotionCommand& out) {
    GuardVerdict v;
    // A ball about to be taken: the fork tips may reach the wall (a ball against it, or in a corner).
    const bool tips = tips_count(p, m, cfg);
    const float clear_now = pb.clearance_now(now_us, tips);
    v.clearance_cm = clear_now;
    // A flip holds for guard_hold_us while it stays clear (no dithering at the edge of the margin).
    if (now_us < until_us_) {
        if (!pb.command_unsafe(trans_mm_s_, rot_deg_s_, now_us, clear_now, tips)) {
            out.trans_mm_s = trans_mm_s_;
            out.rot_deg_s = rot_deg_s_;
            winner = Behaviour::avoiding;
            v.guarded = true;
            return v;
        }
        until_us_ = -1;
    }
    // Only turns (on the spot, creeping, or while backing off) are checked, and only turned the
    // other way: the other replacements tried (a turn the clearer way, a straight back-off, a
    // stop) cost goals and avoided no more walls (docs/experiments.md).
    if (out.rot_deg_s == 0 || out.trans_mm_s > cfg.guard_forward_mm_s) return v;
    // Searches and avoid manoeuvres only: an approach turns toward what it sees.
    const bool search = winner == Behaviour::finding_ball || winner == Behaviour::finding_goal;
    // Near a ball just seen (at a wall, in a corner) the fork has to go where the ball is.
    if (cfg.guard_skip_ball_cm > 0 && !m.ball_held && m.ball.last_seen_us >= 0 &&
        now_us - m.ball.last_seen_us <= cfg.guard_skip_ball_us && m.ball.distance_cm < cfg.guard_skip_ball_cm)
        return v;
    if (search) {
        const Sighting& target = winner == Behaviour::finding_goal ? m.goal : m.ball;
        if (cfg.guard_searches == 0) return v;
        if (cfg.guard_searches == 1 && target.lateral != Side::unknown && !search_forced) return v;
    } else if (winner != Behaviour::avoiding || !cfg.guard_manoeuvres) {
        return v;
    }
    if (!pb.command_unsafe(out.trans_mm_s, out.rot_deg_s, now_us, clear_now, tips)) return v;
    const std::int32_t flipped = -out.rot_deg_s;
    // A turn the guard chose is not turned back for guard_commit_us: two unsafe ways flipped in
    // turn dither (a back-off then never stops turning back and forth).
    if (now_us < commit_until_us_ && (out.rot_deg_s > 0) == commit_left_) return v;
    // The other way must keep clear, or at least keep clearer; with the ball held only keep
    // clear (flipping between two unsafe ways with the ball held dithered, backing far).
    if (pb.command_unsafe(out.trans_mm_s, flipped, now_us, clear_now, tips) &&
        (m.ball_held || pb.command_clearance(out.trans_mm_s, flipped, now_us, tips) <=
                            pb.command_clearance(out.trans_mm_s, out.rot_deg_s, now_us, tips)))
        return v;  // the other way is no better: leave it to the tree and the stall rules
    commit_until_us_ = now_us + cfg.guard_commit_us;
    commit_left_ = flipped > 0;
    // A search carries on the way it was turned until it finds its target (the long way round:
    // back the short way it would meet the wall again); so does a back-off that keeps turning.
    v.flipped = flipped > 0 ? Side::left : Side::right;
    out.rot_deg_s = flipped;
    winner = Behaviour::avoiding;
    v.guarded = true;
    until_us_ = now_us + cfg.guard_hold_us;
    trans_mm_s_ = out.trans_mm_s;
    rot_deg_s_ = out.rot_deg_s;
    ++vetoes_;
    return v;
}

}  // namespace behaviors
