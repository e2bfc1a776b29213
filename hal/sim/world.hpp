// The simulated field: Pioneer 2-DX with a fixed fork, an orange ball, walls and a cyan goal;
// fixed-step, seeded, deterministic physics advanced by the executive's (simulated) clock.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/sim/config.hpp"
#include "hal/sim/rng.hpp"

namespace hal::sim {

// Field and robot geometry in the form the physics step uses (world.cpp builds them;
// world_geometry.hpp has the helpers that measure against them).
namespace world_geometry {
struct Seg {
    double x0, y0, x1, y1;
};
struct Rect {
    double x0, y0, x1, y1;
};
struct Capsule {
    double x0, y0, x1, y1, radius;
};
// Robot-frame shapes of body and fork.
struct RobotShape {
    Rect rects[2];       // body, backstop pad
    Capsule caps[4];     // left straight, left flare, right straight, right flare
    double pocket_x;     // held ball centre
    double tip_x, tip_y; // outer corner of a prong tip (mirror for the other)
};
}  // namespace world_geometry

struct Pose2 {
    double x_cm = 0, y_cm = 0, theta_rad = 0;
};

// What the camera needs of one instant.
struct SceneState {
    Pose2 robot;
    double ball_x_cm = 0, ball_y_cm = 0;
};

// One physics step's state, kept in a ring: the camera renders the past (latency, exposure) and
// the base reports the odometry of the last report instant from it.
struct WorldSample {
    Micros t_us = 0;
    SceneState scene;
    Pose2 odom;                        // what the encoders integrated (noise, slip, stalls)
    double left_cm_s = 0, right_cm_s = 0;  // wheel speeds as the encoders see them
    bool left_stall = false, right_stall = false;
};

// The truth, for tests and the experiment harness.
struct TrueState {
    Micros t_us = 0;
    Pose2 robot;
    double trans_cm_s = 0, rot_rad_s = 0;      // actual body motion
    double ball_x_cm = 0, ball_y_cm = 0;
    double ball_vx_cm_s = 0, ball_vy_cm_s = 0;
    bool ball_held = false;                    // in the fork pocket, carried
    bool ball_in_goal = false;                 // whole ball behind the goal line, in the box
    std::uint32_t goals = 0;                   // entries into the goal since the last place_ball
    Micros first_goal_us = -1;                 // time of the first of them, -1 = none
    bool ball_in_play = true;                  // inside the field (or the goal box): always,
                                               // unless placed outside
    bool blocked = false;                      // this step's motion was cut short by a wall/ball
    Micros blocked_for_us = 0;                 // length of the current blocked episode (gaps
                                               // under 100 ms do not end it)
    bool stuck = false;                        // blocked_for_us >= RobotConfig::stuck_after_us
    std::uint32_t command_overflows = 0;       // setpoints lost: pending queue full
    std::uint64_t steps = 0;
};

class World {
public:
    static constexpr int kHistory = 1024;      // samples kept (1.024 s at 1 ms steps)
    static constexpr int kPendingCommands = 16;
    static constexpr int kWalls = 8;           // segments of the enclosure (walls, goal box)

    // Throws std::invalid_argument (init time only) when check_config() rejects cfg.
    explicit World(const WorldConfig& cfg);

    // Back to time t0 with the given seed: robot at the field centre facing the goal, ball at
    // rest 60 cm ahead of it, odometry zero, no pending commands.
    void reset(std::uint64_t seed, Micros t0 = 0);
    // Placement wipes the history so delayed frames show the new layout; it zeroes odometry
    // (like a P2OS connect) and cancels motion. false when the pose does not fit the field.
    bool place_robot(const Pose2& p);
    bool place_ball(double x_cm, double y_cm, double vx_cm_s = 0, double vy_cm_s = 0);

    // Setpoint (body frame, CCW +) that takes effect at effective_us (>= now); clamped to the
    // speed limits, then reached under the acceleration limits.
    void command(double trans_cm_s, double rot_rad_s, Micros effective_us);

    // Runs fixed steps while now + step <= t; earlier t is a no-op.
    void advance_to(Micros t);
    Micros now_us() const { return now_; }

    const TrueState& truth() const { return truth_; }
    // The sample of the newest step at or before t (clamped to the history kept).
    const WorldSample& sample_at(Micros t) const;
    const WorldConfig& config() const { return cfg_; }

    // Geometry shared with the experiment layout and the tests.
    static bool robot_fits(const WorldConfig& c, const Pose2& p);
    static bool ball_fits(const WorldConfig& c, double x_cm, double y_cm);
    // Distance from the ball surface to the robot body/fork (negative = overlapping).
    static double ball_clearance(const WorldConfig& c, const Pose2& robot, double x_cm,
                                 double y_cm);
    // Centre of a ball held in the fork pocket, robot frame x.
    static double pocket_x_cm(const WorldConfig& c);
    // The enclosure's kWalls segments (field frame, cm): what a range sensor sees besides the ball.
    const world_geometry::Seg* walls() const { return walls_; }

private:
    struct Pending {
        Micros t_us;
        double v, w;
    };
    static constexpr int kTrigMemo = 4;
    void step();
    void record();
    // cos and sin of a, remembered for the last few angles (bit-equal input, so the same bits
    // as calling std::cos / std::sin): a step asks for the same heading several times.
    void cos_sin(double a, double& c, double& s) const;
    // robot_fits() for this world's config with its invariants precomputed (same result).
    bool fits(const Pose2& p) const;
    void robot_step(double dt, Pose2& next, bool& blocked_out);
    void ball_step(double dt, const Pose2& old_pose, Pose2& pose, bool& blocked);
    // ball_step()'s parts (world_ball.cpp): the held ball (carried, or released by a shot); the
    // free ball rolling, off walls and the robot (a squeeze stops the robot); its capture.
    void held_ball_step(double dt, const Pose2& old_pose, Pose2& pose, bool& blocked);
    void roll_ball(double dt, const Pose2& old_pose, Pose2& pose, bool& blocked);
    void try_capture(const Pose2& pose);
    // Velocity of the pocket point (held_y_ across) and the pocket point at y, field frame.
    void pocket_velocity(const Pose2& p, double& vx, double& vy) const;
    void pocket_at(const Pose2& p, double y, double& px, double& py) const;
    // The robot stays at old_pose, wheels stopped and stalled: a ball pinned against a wall.
    void pin_robot(const Pose2& old_pose, Pose2& pose, bool& blocked);
    void ball_walls(double& x, double& y, double& vx, double& vy, double e) const;
    bool ball_hits_wall(double x, double y, double tol) const;
    // Pushes the ball out of the robot at pose p (moving with v, w); returns true on contact.
    bool ball_robot(const Pose2& p, double v, double w, double& x, double& y, double& vx,
                    double& vy) const;
    void update_goal();

    WorldConfig cfg_;
    // Invariants of cfg_, computed once by the same expressions the per-step code used.
    world_geometry::RobotShape shape_;
    world_geometry::Seg walls_[kWalls];
    bool wall_along_x_[kWalls], wall_along_y_[kWalls];  // axis-parallel segments
    double fit_post_clear2_ = 0;  // robot_fits: beyond this squared x distance no goal post reaches
    double fit_inner_x_ = 0, fit_inner_y_ = 0;  // centre within these: every corner inside
    double ball_reach_ = 0;       // ball_robot: no contact farther than this from the centre
    double slip_phi_ = 0, slip_k_ = 0;  // slip process per update
    double pocket_near2_ = 0, pocket_far2_ = 0;  // squared centre distances bracketing the pocket
    // ball_walls near a wall is a pure function of (x, y, vx, vy, e): a ball at rest against a
    // wall asks it the same question every step. Inputs and results of the last two calls.
    struct WallMemo {
        std::uint64_t in[5];
        double out[4];
        bool valid;
    };
    mutable WallMemo wall_memo_[2] = {};
    mutable int wall_memo_next_ = 0;
    mutable std::uint64_t trig_key_[kTrigMemo];
    mutable double trig_c_[kTrigMemo], trig_s_[kTrigMemo];
    mutable int trig_next_ = 0;
    Rng rng_;
    Micros now_ = 0;
    std::uint64_t step_index_ = 0;

    // robot dynamics
    Pose2 pose_;
    double v_ = 0, w_ = 0;             // wheel-driven body speeds after accel limits
    double v_target_ = 0, w_target_ = 0;
    double slip_l_ = 0, slip_r_ = 0;
    double odom_bias_s_ = 0, odom_bias_th_ = 0;
    Pose2 odom_;
    double enc_l_cm_s_ = 0, enc_r_cm_s_ = 0;
    bool stall_l_ = false, stall_r_ = false;
    Micros last_command_us_ = 0;
    Micros last_blocked_us_ = 0, blocked_since_us_ = 0;
    Pending pending_[kPendingCommands];
    int pending_n_ = 0;

    // ball
    double bx_ = 0, by_ = 0, bvx_ = 0, bvy_ = 0;
    bool held_ = false;
    double held_y_ = 0;                // lateral position in the pocket, robot frame
    bool capture_armed_ = true;       // false from a release until the ball leaves the pocket
    bool was_in_goal_ = false;

    TrueState truth_;
    WorldSample history_[kHistory];
    std::uint64_t oldest_step_ = 0;    // steps older than this are not valid history
};

}  // namespace hal::sim
