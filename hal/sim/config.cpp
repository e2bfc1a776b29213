// Start-up check of the simulator settings: the first bad value, named, or nullptr.
#include <cstdio>

#include "hal/sim/config.hpp"
#include "hal/sim/world.hpp"

namespace hal::sim {

const char* check_config(const SimConfig& c, char* buf, std::size_t n) {
    auto bad = [&](const char* name, double v, const char* why) {
        std::snprintf(buf, n, "sim: %s = %g: %s", name, v, why);
        return buf;
    };
    const FieldConfig& f = c.world.field;
    const RobotConfig& r = c.world.robot;
    const BallConfig& b = c.world.ball;
    const CameraSimConfig& k = c.camera;
    if (!(f.length_cm > 0)) return bad("field.length_cm", f.length_cm, "must be > 0");
    if (!(f.width_cm > 0)) return bad("field.width_cm", f.width_cm, "must be > 0");
    if (!(f.goal_width_cm > 0 && f.goal_width_cm < f.width_cm))
        return bad("field.goal_width_cm", f.goal_width_cm, "must be in (0, field width)");
    if (!(f.goal_depth_cm > 2 * b.radius_cm))
        return bad("field.goal_depth_cm", f.goal_depth_cm, "must exceed the ball diameter");
    if (!(f.wall_height_cm > f.line_center_cm + f.line_width_cm / 2))
        return bad("field.wall_height_cm", f.wall_height_cm, "must be above the purple band");
    if (!(b.radius_cm > 0)) return bad("ball.radius_cm", b.radius_cm, "must be > 0");
    if (!(b.rolling_decel_cm_s2 >= 0))
        return bad("ball.rolling_decel_cm_s2", b.rolling_decel_cm_s2, "must be >= 0");
    if (!(b.wall_restitution >= 0 && b.wall_restitution <= 1))
        return bad("ball.wall_restitution", b.wall_restitution, "must be in [0, 1]");
    if (!(r.track_cm > 0)) return bad("robot.track_cm", r.track_cm, "must be > 0");
    if (!(r.max_trans_cm_s > 0)) return bad("robot.max_trans_cm_s", r.max_trans_cm_s, "must be > 0");
    if (!(r.max_rot_rad_s > 0)) return bad("robot.max_rot_rad_s", r.max_rot_rad_s, "must be > 0");
    if (!(r.trans_accel_cm_s2 > 0 && r.trans_decel_cm_s2 > 0 && r.rot_accel_rad_s2 > 0))
        return bad("robot.trans_accel_cm_s2", r.trans_accel_cm_s2, "accelerations must be > 0");
    if (!(r.slip_sigma >= 0 && r.slip_sigma < 0.5))
        return bad("robot.slip_sigma", r.slip_sigma, "must be in [0, 0.5)");
    if (r.slip_tau_us <= 0) return bad("robot.slip_tau_us", double(r.slip_tau_us), "must be > 0");
    if (!(r.odom_error >= 0)) return bad("robot.odom_error", r.odom_error, "must be >= 0");
    if (!(r.fork_slot_cm > 2 * b.radius_cm))
        return bad("robot.fork_slot_cm", r.fork_slot_cm, "must exceed the ball diameter");
    if (!(r.fork_slot_cm + 2 * r.fork_thickness_cm <= r.body_width_cm))
        return bad("robot.fork_slot_cm", r.fork_slot_cm, "fork wider than the body");
    if (!(r.fork_length_cm >= b.radius_cm))
        return bad("robot.fork_length_cm", r.fork_length_cm, "prongs must reach past the ball centre");
    if (r.command_latency_us < 0)
        return bad("robot.command_latency_us", double(r.command_latency_us), "must be >= 0");
    if (c.world.step_us <= 0 || c.world.step_us > 20000)
        return bad("world.step_us", double(c.world.step_us), "must be in (0, 20000]");
    if (k.model.width_px != 160 || k.model.height_px != 120)
        return bad("camera.model.width_px", k.model.width_px, "the simulated camera is 160 x 120");
    if (!(k.model.hfov_deg > 1 && k.model.hfov_deg < 170))
        return bad("camera.model.hfov_deg", k.model.hfov_deg, "must be in (1, 170)");
    if (!(k.model.mount_height_cm > 0 && k.model.mount_height_cm < f.wall_height_cm))
        return bad("camera.model.mount_height_cm", k.model.mount_height_cm,
                   "must be above the floor and below the wall tops");
    if (k.frame_period_us < 0) return bad("camera.frame_period_us", double(k.frame_period_us), "must be >= 0");
    if (k.latency_us < 0) return bad("camera.latency_us", double(k.latency_us), "must be >= 0");
    if (k.motion_blur && (k.blur_samples < 1 || k.blur_samples > 9 || k.blur_samples % 2 == 0))
        return bad("camera.blur_samples", k.blur_samples, "must be odd, 1..9");
    const Micros reach = k.latency_us + k.frame_period_us + (k.motion_blur ? k.exposure_us : 0);
    const Micros kept = static_cast<Micros>(World::kHistory - 2) * c.world.step_us;
    if (reach > kept)
        return bad("camera.latency_us", double(k.latency_us),
                   "latency + frame period + exposure exceed the world history kept");
    if (c.base.report_period_us < 0 || c.base.report_period_us > kept)
        return bad("base.report_period_us", double(c.base.report_period_us),
                   "must be >= 0 and within the world history kept");
    if (k.render_scale != 1 && k.render_scale != 2)
        return bad("camera.render_scale", k.render_scale, "must be 1 or 2");
    if (!(k.gain > 0)) return bad("camera.gain", k.gain, "must be > 0");
    if (!(k.read_noise_dn >= 0 && k.shot_noise_dn >= 0))
        return bad("camera.read_noise_dn", k.read_noise_dn, "noise must be >= 0");
    return nullptr;
}

}  // namespace hal::sim
