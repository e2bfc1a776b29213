// One control cycle, as Figure 3.11 draws it: memory, the stall rules and the avoid tree, each
// level's perceptual condition, the wiring, the one module whose output reaches the motors; then
// the output stage and the geometric layer.
#include "behaviors/subsumption.hpp"

#include <cmath>

#include "behaviors/approaching_goal.hpp"
#include "behaviors/finding_goal.hpp"

namespace behaviors {

namespace {
float clampf(float v, float lim) { return v > lim ? lim : (v < -lim ? -lim : v); }
}  // namespace

bool Controller::init(const BehaviorConfig& cfg, const J48Tree& avoid_tree, std::string& error) {
    if (!avoiding_.init(cfg.avoiding, avoid_tree, error)) return false;
    cfg_ = cfg;
    geometry_.init(cfg.geometry);
    reset();
    return true;
}

void Controller::reset() {
    prediction_.reset();
    memory_ = Memory{};
    rng_ = SideRng(static_cast<std::uint64_t>(cfg_.seed));
    report_ = ArbiterReport{};
    stats_ = ControllerStats{};
    search_.reset();
    approach_.reset();
    shooting_.reset();
    avoiding_.reset();
    stall_.reset();
    geometry_.reset();
    last_ = wanted_ = MotionCommand{};
    last_step_us_ = -1;
}

MotionCommand Controller::step(const vision::Percept& p, std::int64_t now_us, bool base_stalled) {
    return step_impl(p, now_us, base_stalled, nullptr);
}

MotionCommand Controller::step(const vision::Percept& p, std::int64_t now_us, bool base_stalled, const Odometry& odo) {
    return step_impl(p, now_us, base_stalled, &odo);
}

MotionCommand Controller::step_impl(const vision::Percept& p, std::int64_t now_us, bool base_stalled,
                                    const Odometry* odo) {
    search_.note_cycle(now_us);
    // ---- memory (its own perceptual input: ball and goal predicted over the latency), and the
    // geometric layer's view of the walls (at the frame's pose) ----
    const vision::Percept q = prediction_.apply(p, now_us, odo, last_, cfg_.prediction, cfg_.geometry.camera_x_cm);
    memory_.update(q, now_us, cfg_.memory);
    geometry_.observe(p, now_us, odo, memory_, avoiding_.running(now_us));
    ArbiterReport r;
    r.t_us = p.t_us;

    // ---- stall rules: commanded to move and not moving, the avoid manoeuvre escapes ----
    if (stall_.update(p, base_stalled, memory_.ball_held, last_, wanted_, last_step_us_, now_us, cfg_.stall) &&
        avoiding_.on_stall(now_us, wanted_.rot_deg_s, memory_, rng_, last_.trans_mm_s))
        shooting_.interrupt(now_us);

    // ---- avoiding (the horizontal layer): the tree on the line region ----
    approach_.update(q, memory_, cfg_.approaching_ball);  // ball first looks at the approach's aim
    const bool ball_first = avoiding_.ball_first(q, memory_, approach_.aim_off_deg());
    Collision collision = avoiding_.ask(p, memory_, ball_first, rng_, now_us);
    r.tree_class = collision.tree_class;
    // With the forward gate, a collision answer waits for the level below's command (below),
    // unless a shot is about to start (it drives forward).
    // The goal centred, or in line while the safety filter held approaching goal's last command.
    const bool turn_held = report_.filtered && report_.winner == Behaviour::approaching_goal;
    const bool centred = goal_centred(memory_, cfg_.approaching_goal) ||
                         (turn_held && goal_in_line(memory_, cfg_.approaching_goal));
    const bool shot_due = !shooting_.running(now_us) && memory_.ball_held && centred;
    if (collision.ahead && (!(cfg_.avoiding.avoid_min_forward_mm_s > 0) || shot_due)) {
        avoiding_.start(now_us, collision.away, false, last_.trans_mm_s);
        shooting_.interrupt(now_us);
        collision.ahead = false;
    }

    // ---- shooting: the ball held and the goal centred start a shot, which releases the ball ----
    if (!avoiding_.running(now_us) && !shooting_.running(now_us) && memory_.ball_held && centred) {
        shooting_.start(now_us, memory_.goal.distance_cm, cfg_.shooting);
        memory_.release();
    }
    shooting_.update(now_us, memory_.goal.seen_now, memory_.goal.distance_cm, cfg_.shooting);
    r.shot_long = shooting_.last_long();

    // ---- each level's perceptual condition ----
    std::uint8_t active = finding_ball_active() ? bit(Behaviour::finding_ball) : 0;
    if (approaching_ball_active(memory_, geometry_.way_round_active())) active |= bit(Behaviour::approaching_ball);
    if (finding_goal_active(memory_)) active |= bit(Behaviour::finding_goal);
    if (approaching_goal_active(memory_, cfg_.approaching_goal)) active |= bit(Behaviour::approaching_goal);
    if (shooting_.running(now_us)) active |= bit(Behaviour::shooting);
    if (avoiding_.running(now_us)) active |= bit(Behaviour::avoiding);

    // ---- the wiring, and the one module whose output reaches the motors; a second pass when
    // the forward gate lets a collision answer take over from the level below ----
    Arbitration a;
    MotionCommand out;
    for (int pass = 0; pass < 2; ++pass) {
        a = arbitrate(active);
        out = command_of(a.winner, p, now_us);
        if (!collision.ahead || a.winner == Behaviour::avoiding) break;
        if (!avoiding_.take_over(collision, p, out, last_.trans_mm_s, now_us)) break;
        shooting_.interrupt(now_us);
        collision.ahead = false;
        active |= bit(Behaviour::avoiding);
    }
    Behaviour winner = a.winner;
    search_.after_arbitration(winner, avoiding_.turn_deg_s());

    // ---- the output stage, then the geometric layer: the command against the known walls ----
    limit(winner, now_us, out);
    const GeometryReport g = geometry_.apply(p, now_us, memory_, search_.forced(), winner, out);
    if (g.guarded) active |= bit(Behaviour::avoiding);
    if (g.flipped != Side::unknown) {
        search_.force(g.flipped);  // the search carries on the way the guard turned it
        avoiding_.follow_flip(now_us, g.wanted.rot_deg_s);
    }
    wanted_ = g.wanted;
    last_ = out;
    last_step_us_ = now_us;
    out.t_us = p.t_us;
    out.active = winner;

    r.stall_escape = avoiding_.running(now_us) && avoiding_.escape();
    r.guarded = g.guarded;
    r.filtered = g.filtered;
    r.via = static_cast<std::int8_t>(geometry_.way_round_phase());
    r.clearance_cm = g.clearance_cm;
    r.winner = winner;
    r.active = active;
    r.suppressed = a.suppressed;
    r.inhibited = a.inhibited;
    report_ = r;
    collect_stats(winner);
    return out;
}

MotionCommand Controller::command_of(Behaviour winner, const vision::Percept& p, std::int64_t now_us) {
    MotionCommand out;
    switch (winner) {
        case Behaviour::finding_ball:
            search_.command(finding_ball_input(memory_, cfg_.finding_ball), memory_, cfg_.finding_ball,
                            cfg_.avoiding.avoid_line_side_deg, rng_, now_us, out);
            break;
        case Behaviour::finding_goal:  // the search module on its suppressing input
            search_.command(finding_goal_input(memory_, cfg_.finding_goal), memory_, cfg_.finding_ball,
                            cfg_.avoiding.avoid_line_side_deg, rng_, now_us, out);
            break;
        case Behaviour::approaching_ball: out = approach_ball(p, now_us); break;
        case Behaviour::approaching_goal:  // the servo on its suppressing input
            out = servo(approaching_goal_input(memory_, cfg_.approaching_goal));
            break;
        case Behaviour::shooting: out = shooting_.command(now_us, cfg_.shooting); break;
        case Behaviour::avoiding: out = avoiding_.command(now_us); break;
        case Behaviour::none:
        case Behaviour::count: break;
    }
    return out;
}

MotionCommand Controller::approach_ball(const vision::Percept& p, std::int64_t now_us) {
    const ApproachingBallConfig& cfg = cfg_.approaching_ball;
    if (!geometry_.way_round_active()) return servo(approach_.input(memory_, cfg));
    MotionCommand out = ApproachingBall::toward(geometry_.waypoint(now_us), cfg);
    if (geometry_.vet_way_round(p, now_us, cfg_.avoiding.avoid_back_mm_s, out) == WayRoundVet::gave_up) {
        // Given up: the plain approach, or (the ball out of view) a stop this cycle, the search next.
        out = memory_.ball.seen_now ? servo(approach_.input(memory_, cfg)) : MotionCommand{};
    }
    return out;
}

void Controller::limit(Behaviour winner, std::int64_t now_us, MotionCommand& out) const {
    out.trans_mm_s = static_cast<std::int32_t>(clampf(static_cast<float>(out.trans_mm_s), cfg_.max_trans_mm_s));
    out.rot_deg_s = static_cast<std::int32_t>(clampf(static_cast<float>(out.rot_deg_s), cfg_.max_rot_deg_s));
    if (memory_.ball_held && winner != Behaviour::shooting)
        out.rot_deg_s = static_cast<std::int32_t>(clampf(static_cast<float>(out.rot_deg_s), cfg_.hold_max_rot_deg_s));
    // Carrying the ball, the speed comes down no faster than the fork's lip can hold it (the
    // shot's stop and the avoid manoeuvre are meant to be abrupt).
    if (memory_.ball_held && winner != Behaviour::shooting && winner != Behaviour::avoiding && last_step_us_ >= 0 &&
        last_.trans_mm_s > 0) {
        const double dt_s = static_cast<double>(now_us - last_step_us_) * 1e-6;
        const auto floor_mm_s = static_cast<std::int32_t>(std::ceil(last_.trans_mm_s - cfg_.hold_decel_mm_s2 * dt_s));
        if (out.trans_mm_s < floor_mm_s) out.trans_mm_s = floor_mm_s;
    }
}

void Controller::collect_stats(Behaviour winner) {
    ++stats_.cycles;
    ++stats_.cycles_in[static_cast<int>(winner)];
    const AvoidingStats& av = avoiding_.stats();
    stats_.avoid_triggers = av.avoid_triggers;
    stats_.stall_escapes = av.stall_escapes;
    stats_.tree_queries = av.tree_queries;
    stats_.tree_missing = av.tree_missing;
    stats_.visual_stalls = stall_.visual_stalls();
    const GeometryStats gs = geometry_.stats();
    stats_.guard_vetoes = gs.guard_vetoes;
    stats_.filter_changes = gs.filter_changes;
    stats_.filter_no_safe = gs.filter_no_safe;
    stats_.short_shots = shooting_.short_shots();
    stats_.long_shots = shooting_.long_shots();
}

}  // namespace behaviors
