// Experiment trials in the simulated field: placement from the thesis's cells, the stop rules,
// time per behaviour, avoiding situations and corner regains.
#include "firmware/trial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"

namespace fw {

const char* outcome_name(Outcome o) {
    switch (o) {
        case Outcome::goal: return "goal";
        case Outcome::stuck: return "stuck";
        case Outcome::timeout: return "timeout";
        case Outcome::ball_out: return "ball out";
        case Outcome::setup_error: return "setup error";
    }
    return "?";
}

bool is_corner_cell(int c) { return c == 1 || c == 4 || c == 21 || c == 24; }

namespace {

constexpr double kSituationCm = 10.0;  // front this close to a wall: an avoiding situation
constexpr double kClearCm = 18.0;      // ...that ends when it is this far again
constexpr double kTouchCm = 0.75;      // closer than this: touching the wall
constexpr double kBallNearCm = 30.0;   // ball centre this close to the fork pocket: a ball situation
// Stuck = pinned: for kPinnedWindowS seconds the robot stayed within kPinnedCm of one position
// and kPinnedDeg of one heading. The World's own TrueState::stuck (blocked for 3 s while driven)
// is not used: it also fires while the robot slides along a wall it touches, or reverses out
// of a start cell 1 cm from a side wall, i.e. while it frees itself.
constexpr double kPinnedWindowS = 10.0;
constexpr double kPinnedCm = 5.0;
constexpr double kPinnedDeg = 15.0;

// Distance from a field point to the nearest wall; the goal mouth is open (no wall there).
double wall_distance(const hal::sim::FieldConfig& f, double x, double y) {
    const double hx = f.length_cm / 2, hy = f.width_cm / 2;
    double d = std::min({x + hx, hy - y, y + hy});
    if (std::fabs(y) > f.goal_width_cm / 2) d = std::min(d, hx - x);
    return d;
}

// Nearest approach of the robot's front (bumper corners, fork tips) to a wall; *part (if given)
// gets which point: 0/1 left/right bumper corner, 2/3 left/right fork tip.
double front_wall_distance(const hal::sim::WorldConfig& w, const hal::sim::Pose2& p, int* part = nullptr) {
    const hal::sim::RobotConfig& r = w.robot;
    const double bumper = r.body_offset_cm + r.body_length_cm / 2;
    const double tip = bumper + r.fork_pad_cm + r.fork_length_cm;
    const double tip_y = r.fork_slot_cm / 2 + r.fork_thickness_cm + r.fork_flare_cm;
    const double pts[4][2] = {{bumper, r.body_width_cm / 2}, {bumper, -r.body_width_cm / 2}, {tip, tip_y}, {tip, -tip_y}};
    const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
    double d = 1e9;
    for (int i = 0; i < 4; ++i) {
        const double di = wall_distance(w.field, p.x_cm + c * pts[i][0] - s * pts[i][1], p.y_cm + s * pts[i][0] + c * pts[i][1]);
        if (di < d) {
            d = di;
            if (part) *part = i;
        }
    }
    return d;
}

// The field's ground truth after cycle c, into the flight recorder's log (experiments --record).
void record_truth(Firmware& firmware, std::uint64_t c, const hal::sim::TrueState& t) {
    hal::log::TruthRecord r{};
    r.cycle = c;
    r.t_us = t.t_us;
    r.robot_x_cm = t.robot.x_cm;
    r.robot_y_cm = t.robot.y_cm;
    r.robot_theta_rad = t.robot.theta_rad;
    r.ball_x_cm = t.ball_x_cm;
    r.ball_y_cm = t.ball_y_cm;
    r.goals = t.goals;
    r.ball_held = t.ball_held;
    r.ball_in_play = t.ball_in_play;
    r.blocked = t.blocked;
    r.stuck = t.stuck;
    firmware.recorder().record_truth(r);
}

}  // namespace

void run_trial(const Config& base_cfg, const TrialSpec& spec, TrialResult& out) {
    out = TrialResult{};
    out.spec = spec;
    out.corner = is_corner_cell(spec.triplet.ball_cell);

    Config cfg = base_cfg;
    cfg.sim.world.seed = spec.seed;
    cfg.sim.camera.seed = spec.seed * 7919 + 17;
    cfg.behaviors.params.seed = static_cast<std::int64_t>(spec.seed);
    cfg.sim.camera.gain = spec.gain;
    if (spec.read_noise_dn >= 0) cfg.sim.camera.read_noise_dn = spec.read_noise_dn;
    if (spec.latency_us >= 0) cfg.sim.camera.latency_us = spec.latency_us;
    if (spec.blur >= 0) cfg.sim.camera.motion_blur = spec.blur > 0;
    if (spec.slip_sigma >= 0) cfg.sim.world.robot.slip_sigma = spec.slip_sigma;
    if (spec.render_scale > 0) cfg.sim.camera.render_scale = spec.render_scale;
    if (spec.record_dir) {
        cfg.recorder.enabled = true;
        cfg.recorder.dir = spec.record_dir;
    }
    cfg.apply_camera_model();

    hal::sim::InitialPoses poses;
    if (!hal::sim::initial_poses(spec.triplet, cfg.sim.world, poses, out.error, sizeof out.error)) return;

    static HalSet hal_set;  // static: the firmware and the field are big, and built per trial
    static Firmware firmware;
    hal::SimClock clock;
    hal::MonotonicClock meter;
    std::string err;
    if (!hal_set.init(cfg, clock.now_us(), err) ||
        !firmware.init(cfg, clock, meter,
                       spec.camera_hook ? *spec.camera_hook(hal_set.camera(), spec.camera_ctx) : hal_set.camera(),
                       hal_set.base(), err)) {
        std::snprintf(out.error, sizeof out.error, "%s", err.c_str());
        return;
    }
    hal::sim::World& world = *hal_set.world();
    if (!world.place_robot(poses.robot) || !world.place_ball(poses.ball_x_cm, poses.ball_y_cm)) {
        std::snprintf(out.error, sizeof out.error, "trial %d: placement does not fit the field", spec.index);
        return;
    }
    out.start_robot_x_cm = poses.robot.x_cm;
    out.start_robot_y_cm = poses.robot.y_cm;
    out.start_robot_theta_rad = poses.robot.theta_rad;
    out.start_ball_x_cm = poses.ball_x_cm;
    out.start_ball_y_cm = poses.ball_y_cm;

    const double period_s = static_cast<double>(cfg.loop.period_us) * 1e-6;
    const std::uint64_t max_cycles = static_cast<std::uint64_t>(spec.timeout_us / cfg.loop.period_us);
    bool in_situation = false, touched = false;
    int situation_kind = 0;  // 0 the wall alone, 1 the ball at the fork, 2 placed there
    double opened_s = 0;
    const double pocket_cm = hal::sim::World::pocket_x_cm(cfg.sim.world);
    // The pinned test: where the robot last left the kPinnedCm / kPinnedDeg neighbourhood.
    hal::sim::Pose2 anchor = poses.robot;
    hal::Micros anchor_us = world.truth().t_us;
    out.outcome = Outcome::timeout;
    for (std::uint64_t c = 0; c < max_cycles; ++c) {
        firmware.run_cycle();
        const hal::sim::TrueState& t = world.truth();
        if (spec.record_dir) record_truth(firmware, c, t);
        const behaviors::Behaviour active = firmware.blackboard().command.active;
        out.behaviour_s[static_cast<int>(active)] += period_s;
        out.cycles = c + 1;
        if (t.ball_held) out.ball_ever_held = true;
        {
            double turned = std::fabs(t.robot.theta_rad - poses.robot.theta_rad);
            turned = std::fmod(turned, 2 * M_PI);
            if (turned > M_PI) turned = 2 * M_PI - turned;
            out.max_turn_deg = std::max(out.max_turn_deg, turned * 180 / M_PI);
        }

        int part = 0;
        const double d = front_wall_distance(cfg.sim.world, t.robot, &part);
        const bool shooting = active == behaviors::Behaviour::shooting;
        if (!in_situation && d < kSituationCm && !shooting) {
            in_situation = true;
            touched = false;
            situation_kind = 0;
            opened_s = static_cast<double>(t.t_us) * 1e-6;
            if (c == 0) {
                situation_kind = 2;
                out.placed_against_wall = true;
            } else {
                const double cs = std::cos(t.robot.theta_rad), sn = std::sin(t.robot.theta_rad);
                const double px = t.robot.x_cm + cs * pocket_cm, py = t.robot.y_cm + sn * pocket_cm;
                if (t.ball_held || std::hypot(t.ball_x_cm - px, t.ball_y_cm - py) < kBallNearCm) situation_kind = 1;
            }
            if (situation_kind == 0) ++out.avoid_situations;
            if (situation_kind == 1) ++out.ball_situations;
        }
        if (in_situation) {
            if (d < kTouchCm && !touched) {
                touched = true;
                if (situation_kind != 2 && out.touch_n < TrialResult::kMaxTouches) {
                    const behaviors::MotionCommand& m = firmware.blackboard().command;
                    Touch& k = out.touches[out.touch_n++];
                    k.t_s = static_cast<float>(static_cast<double>(t.t_us) * 1e-6);
                    k.opened_s = static_cast<float>(opened_s);
                    k.part = static_cast<std::int8_t>(part);
                    k.kind = static_cast<std::int8_t>(situation_kind);
                    k.escape = firmware.blackboard().controller.report().stall_escape;
                    k.active = active;
                    k.trans_mm_s = static_cast<std::int16_t>(m.trans_mm_s);
                    k.rot_deg_s = static_cast<std::int16_t>(m.rot_deg_s);
                    k.robot_x_cm = static_cast<float>(t.robot.x_cm);
                    k.robot_y_cm = static_cast<float>(t.robot.y_cm);
                    k.robot_theta_rad = static_cast<float>(t.robot.theta_rad);
                    k.ball_x_cm = static_cast<float>(t.ball_x_cm);
                    k.ball_y_cm = static_cast<float>(t.ball_y_cm);
                    const behaviors::ArbiterReport& ar = firmware.blackboard().controller.report();
                    k.map_clear_cm = ar.clearance_cm;
                    const behaviors::WallMap& wm = firmware.blackboard().controller.wall_map();
                    k.walls = static_cast<std::int8_t>(wm.size());
                    k.inferred = static_cast<std::int8_t>(wm.known() - wm.size());
                    k.via = ar.via;
                } else if (situation_kind != 2) {
                    ++out.touches_dropped;
                }
            }
            if (d > kClearCm) {
                in_situation = false;
                if (!touched && situation_kind == 0) ++out.avoided;
                if (!touched && situation_kind == 1) ++out.ball_avoided;
            }
        }
        if (spec.trace) {
            const vision::Percept& pc = firmware.blackboard().percept;
            const behaviors::MotionCommand& m = firmware.blackboard().command;
            const behaviors::ArbiterReport& ar = firmware.blackboard().controller.report();
            std::fprintf(stderr,
                         "t=%6.2f robot %6.1f %6.1f %6.1f ball %6.1f %6.1f held=%d blk=%d front=%5.1f | %-16s v=%4d w=%4d"
                         " | ball %c %5.1f %5.1f a=%4d y0=%2d goal %c %5.1f %5.1f line %c row=%4.1f tree=%d esc=%d"
                         " | walls %d+%d clear %5.1f%s via %d%s\n",
                         static_cast<double>(t.t_us) * 1e-6, t.robot.x_cm, t.robot.y_cm, t.robot.theta_rad * 180 / M_PI,
                         t.ball_x_cm, t.ball_y_cm, t.ball_held, t.blocked, d, behaviors::behaviour_name(active),
                         m.trans_mm_s, m.rot_deg_s, pc.ball.seen ? '+' : '-', pc.ball.bearing_deg, pc.ball.distance_cm,
                         pc.ball.area_px, pc.ball.y0, pc.goal.seen ? '+' : '-', pc.goal.bearing_deg, pc.goal.distance_cm,
                         pc.line_seen ? '+' : '-', pc.line_features.ic_row, ar.tree_class, ar.stall_escape,
                         firmware.blackboard().controller.wall_map().size(),
                         firmware.blackboard().controller.wall_map().known() - firmware.blackboard().controller.wall_map().size(),
                         static_cast<double>(ar.clearance_cm < 1e8f ? ar.clearance_cm : -99.0f), ar.guarded ? " GUARD" : "", ar.via, ar.filtered ? " FILT" : "");
        }
        if (c % 3 == 0 && out.path_n < TrialResult::kMaxPath) {
            PathPoint& p = out.path[out.path_n++];
            p.t_s = static_cast<float>(static_cast<double>(t.t_us) * 1e-6);
            p.robot_x_cm = static_cast<float>(t.robot.x_cm);
            p.robot_y_cm = static_cast<float>(t.robot.y_cm);
            p.robot_theta_rad = static_cast<float>(t.robot.theta_rad);
            p.ball_x_cm = static_cast<float>(t.ball_x_cm);
            p.ball_y_cm = static_cast<float>(t.ball_y_cm);
            p.active = active;
        }
        if (t.goals > 0) {
            out.outcome = Outcome::goal;
            break;
        }
        {
            double dth = std::fabs(t.robot.theta_rad - anchor.theta_rad);
            if (dth > M_PI) dth = 2 * M_PI - dth;
            if (std::hypot(t.robot.x_cm - anchor.x_cm, t.robot.y_cm - anchor.y_cm) >= kPinnedCm ||
                dth * 180 / M_PI >= kPinnedDeg) {
                anchor = t.robot;
                anchor_us = t.t_us;
            } else if (static_cast<double>(t.t_us - anchor_us) * 1e-6 >= kPinnedWindowS) {
                out.outcome = Outcome::stuck;
                break;
            }
        }
        if (!t.ball_in_play) {
            out.outcome = Outcome::ball_out;
            break;
        }
    }
    // A situation still open at the end counts as avoided only if it never touched and the trial
    // did not end stuck against the wall.
    if (in_situation && !touched && out.outcome != Outcome::stuck) {
        if (situation_kind == 0) ++out.avoided;
        if (situation_kind == 1) ++out.ball_avoided;
    }
    out.regained = out.corner && out.ball_ever_held;
    out.duration_s = static_cast<double>(out.cycles) * period_s;
    out.safe_states = firmware.executive().loop_stats().safe_states;
    out.avoid_triggers = firmware.blackboard().controller.stats().avoid_triggers;
    out.stall_escapes = firmware.blackboard().controller.stats().stall_escapes;
    firmware.stop();
}

}  // namespace fw
