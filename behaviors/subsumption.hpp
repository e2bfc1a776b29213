// The control system of thesis section 3.3: memory, the six behaviours and their subsumption
// wiring (inhibition on outputs, suppression on inputs), one step per percept, allocation-free.
#pragma once
#include <cstdint>
#include <string>

#include "behaviors/config.hpp"
#include "behaviors/j48.hpp"
#include "behaviors/memory.hpp"
#include "behaviors/motion.hpp"
#include "vision/percept.hpp"

namespace behaviors {

constexpr int kBehaviourCount = static_cast<int>(Behaviour::count);
constexpr std::uint8_t bit(Behaviour b) { return static_cast<std::uint8_t>(1u << static_cast<unsigned>(b)); }

// The thesis's two ways a higher level subsumes a lower one (section 2.3.2):
//  inhibit:  the higher level's output is connected to the lower one's output; while the higher
//            level is active the lower one's output is blocked.
//  suppress: the higher level's output is connected to the lower one's input; while the higher
//            level is active its message replaces the lower one's normal input (the lower
//            module runs on it, and what comes out is the higher level's command).
enum class Link : std::uint8_t { inhibit, suppress };

struct Wire {
    Behaviour from;  // the subsuming (higher) level
    Behaviour to;    // the subsumed (lower) level
    Link link;
    const char* why;
};

// Levels, lowest first: finding ball, approaching ball, finding goal, approaching goal, shooting
// (the vertical stack), then avoiding (the horizontal layer that overrides all of them).
// Finding ball and finding goal share one turn-on-the-spot module (search); approaching ball
// and approaching goal share one centring module (servo).
inline constexpr Wire kWiring[] = {
    {Behaviour::approaching_ball, Behaviour::finding_ball, Link::inhibit, "ball in view: stop searching"},
    {Behaviour::finding_goal, Behaviour::finding_ball, Link::suppress,
     "ball held: the goal's remembered side replaces the ball's at the search module's input"},
    {Behaviour::approaching_goal, Behaviour::approaching_ball, Link::suppress,
     "ball held, goal in view: the goal's bearing replaces the ball's at the servo's input"},
    {Behaviour::approaching_goal, Behaviour::finding_ball, Link::inhibit, "goal in view: stop searching"},
    {Behaviour::shooting, Behaviour::approaching_goal, Link::inhibit, "shot under way"},
    {Behaviour::shooting, Behaviour::finding_goal, Link::inhibit, "shot under way"},
    {Behaviour::shooting, Behaviour::approaching_ball, Link::inhibit, "shot under way"},
    {Behaviour::shooting, Behaviour::finding_ball, Link::inhibit, "shot under way"},
    {Behaviour::avoiding, Behaviour::shooting, Link::inhibit, "collision ahead"},
    {Behaviour::avoiding, Behaviour::approaching_goal, Link::inhibit, "collision ahead"},
    {Behaviour::avoiding, Behaviour::finding_goal, Link::inhibit, "collision ahead"},
    {Behaviour::avoiding, Behaviour::approaching_ball, Link::inhibit, "collision ahead"},
    {Behaviour::avoiding, Behaviour::finding_ball, Link::inhibit, "collision ahead"},
};

// What the arbiter decided this cycle (bit masks use bit(Behaviour)).
struct ArbiterReport {
    std::int64_t t_us = 0;
    Behaviour winner = Behaviour::none;
    std::uint8_t active = 0;      // levels whose perceptual conditions hold (or whose timer runs)
    std::uint8_t inhibited = 0;   // levels whose output a higher level blocked
    std::uint8_t suppressed = 0;  // levels whose input a higher level replaced
    std::int8_t tree_class = -1;  // avoid tree's answer on this percept; -1: not asked or missing
    bool shot_long = false;       // the running (or last) shot is a long one
    bool stall_escape = false;    // the running avoid manoeuvre was started by a wheel stall
    bool guarded = false;         // the wall guard replaced the winner's command this cycle
    bool filtered = false;        // the safety filter changed the final command this cycle
    std::int8_t via = -1;         // approach of a ball at a wall through a point off it: -1 off,
                                  // 0 driving to that point, 1 turning to face the ball
    float clearance_cm = 1e9f;    // footprint's clearance to the known walls now (1e9: none known)
};

// The base's odometry as the behaviours need it (the caller converts from its HAL type).
struct Odometry {
    bool valid = false;
    std::int64_t t_us = 0;   // time of the report
    float x_cm = 0, y_cm = 0, th_rad = 0;
};

struct ControllerStats {
    std::uint64_t cycles = 0;
    std::uint64_t cycles_in[kBehaviourCount] = {};  // cycles each behaviour won
    std::uint64_t avoid_triggers = 0;   // back-off manoeuvres started by the tree
    std::uint64_t stall_escapes = 0;    // back-off manoeuvres started by a wheel stall
    std::uint64_t visual_stalls = 0;    // ... of them by an image that stopped moving
    std::uint64_t tree_queries = 0;
    std::uint64_t tree_missing = 0;     // line features the tree could not route (NaN)
    std::uint64_t guard_vetoes = 0;     // commands the wall guard replaced (first cycle of each hold)
    std::uint64_t filter_changes = 0;   // cycles the safety filter changed the command
    std::uint64_t filter_no_safe = 0;   // ...of them with no candidate keeping clear (the clearest went out)
    std::uint64_t short_shots = 0;
    std::uint64_t long_shots = 0;
};

// Deterministic random source for the "random side" decisions (splitmix64).
class SideRng {
public:
    explicit SideRng(std::uint64_t seed = 1) : s_(seed) {}
    Side next_side();

private:
    std::uint64_t s_;
};

class Controller {
public:
    // tree must outlive the controller; it must be loaded and have cfg.avoid_collision_label as
    // one of its classes. Returns false with a message otherwise.
    bool init(const BehaviorConfig& cfg, const J48Tree& avoid_tree, std::string& error);
    // Back to the state right after init (a new trial), the random source re-seeded.
    void reset();

    // One cycle: memory, behaviours, arbitration. now_us is the cycle time; base_stalled is the
    // base's newest stall report (either wheel), false when the caller has none.
    MotionCommand step(const vision::Percept& p, std::int64_t now_us, bool base_stalled = false);
    // The same with the base's odometry: with cfg.wall_guard the wall map is kept and the guard runs.
    MotionCommand step(const vision::Percept& p, std::int64_t now_us, bool base_stalled, const Odometry& odo);
    const WallMap& wall_map() const { return wall_map_; }

    const ArbiterReport& report() const { return report_; }
    const Memory& memory() const { return memory_; }
    const ControllerStats& stats() const { return stats_; }
    const BehaviorConfig& config() const { return cfg_; }

private:
    MotionCommand step_impl(const vision::Percept& p, std::int64_t now_us, bool base_stalled, const Odometry* odo);
    // Odometry pose played forward to t_us with the velocity odometry shows.
    Pose2f pose_at(std::int64_t t_us) const;
    // One dt of the base as the guard and the filter play it: the speeds (cm/s, rad/s) toward the
    // targets within its acceleration limits, then the pose at the midpoint heading.
    void advance(Pose2f& q, float& v, float& w, float vt, float wt, float dt) const;
    // Smallest clearance over the command played forward from now; the footprint at each step.
    float command_clearance(std::int32_t trans_mm_s, std::int32_t rot_deg_s, std::int64_t now_us, bool tips) const;
    // The outline's clearance to the known walls now (tips: the fork tips count).
    float clearance_now(std::int64_t now_us, bool tips) const;
    bool command_unsafe(std::int32_t trans_mm_s, std::int32_t rot_deg_s, std::int64_t now_us, float clear_now,
                        bool tips) const;
    void guard(const vision::Percept& p, std::int64_t now_us, Behaviour& winner, MotionCommand& out);
    // Smallest clearance while the command runs for safety_hold_us and the base then brakes to a
    // stop (given up, the result below it, once it falls below stop_below).
    float braking_clearance(float trans_mm_s, float rot_deg_s, std::int64_t now_us, unsigned mask,
                            float stop_below = -1e9f) const;
    // The last word: the nearest command that can still stop short of the known walls.
    void safety_filter(const vision::Percept& p, std::int64_t now_us, MotionCommand& out);
    // The goal mouth from this percept's goal (its bearing where it meets a seen wall), f the
    // pose the frame was taken at.
    void update_mouth(const vision::Percept& p, const Pose2f& f);
    // Whether the fork tips count against the walls: not near a ball about to be taken (it may
    // lie against a wall or in a corner).
    bool tips_count(const vision::Percept& p) const;
    bool filtered_ = false;
    void update_via(const vision::Percept& p, std::int64_t now_us);
    void command_via(std::int64_t now_us, MotionCommand& out) const;
    bool via_active_ = false;
    int via_phase_ = 0;
    std::int64_t via_since_us_ = -1;
    std::int64_t via_done_us_ = -1;  // last hand-over to the normal approach
    float via_x_ = 0, via_y_ = 0, via_ball_x_ = 0, via_ball_y_ = 0;  // odometry frame, cm
    WallMap wall_map_;
    Footprint footprint_;
    Odometry odo_;  // the newest report
    float odo_v_cm_s_ = 0, odo_w_rad_s_ = 0;  // velocity from the last two reports
    std::int64_t guard_until_us_ = -1;
    bool guarded_ = false;          // this cycle's command came from the guard
    std::int64_t guard_commit_until_us_ = -1;  // the guard's last flip is not flipped back until then
    bool guard_commit_left_ = false;
    float report_clear_cm_ = 1e9f;
    std::int32_t guard_trans_mm_s_ = 0, guard_rot_deg_s_ = 0;
    void command_search(Side side, Side lateral, float rot_deg_s, bool goal_input, std::int64_t now_us,
                        MotionCommand& out);
    void command_servo(bool goal_input, MotionCommand& out);
    // The approach's aim off the ball (deg, + = left of it) for a ball at a wall; 0 otherwise.
    float wall_square_aim_deg(const vision::Percept& p) const;
    float ball_aim_off_deg_ = 0;  // this cycle's wall_square_aim_deg
    bool avoid_running(std::int64_t now_us) const { return avoid_start_us_ >= 0 && now_us < avoid_end_us_; }
    bool shot_running(std::int64_t now_us) const { return shot_start_us_ >= 0 && now_us < shot_end_us_; }

    BehaviorConfig cfg_;
    const J48Tree* tree_ = nullptr;
    int collision_class_ = -1;
    Memory memory_;
    SideRng rng_;
    ArbiterReport report_;
    ControllerStats stats_;

    // search module: the random side drawn for the current search, kept until it ends
    Side search_drawn_ = Side::unknown;
    Side search_forced_ = Side::unknown;  // the wall guard turned this search: it keeps that side
    int search_source_ = -1;  // 0 ball, 1 goal: a new source draws a new side
    std::int64_t search_since_us_ = -1;  // start of the current turn of the search
    std::int64_t wander_until_us_ = -1;  // straight leg of the search until then
    std::int64_t first_step_us_ = -1;    // time of the first step since reset
    // shot timers: kick until shot_kick_end_us_, then brake until shot_end_us_
    std::int64_t shot_start_us_ = -1, shot_kick_end_us_ = -1, shot_end_us_ = -1;
    float shot_mm_s_ = 0;
    float shot_goal_cm_ = 0;  // goal distance when the shot started
    // the last command, for ramping the speed down gently while the ball is held
    std::int64_t last_step_us_ = -1;
    std::int32_t last_trans_mm_s_ = 0;
    std::int32_t last_rot_deg_s_ = 0;
    // The last command before the safety filter: what the behaviours wanted (a robot the filter
    // holds still while they want to move is stalled as far as the escape rules go).
    std::int32_t wanted_trans_mm_s_ = 0, wanted_rot_deg_s_ = 0;
    std::int64_t stalled_since_us_ = -1;  // start of the current run of stall reports
    bool escape_ = false;                 // the running manoeuvre is a stall escape
    vision::ObjectObservation prev_ball_, prev_goal_, prev_line_;  // last frame's objects
    bool prev_valid_ = false;
    std::int64_t static_since_us_ = -1;   // start of the current run of unchanged frames
    bool image_static(const vision::Percept& p) const;
    void start_manoeuvre(std::int64_t now_us, Side turn_to, bool escape);
    // avoid manoeuvre timers: back off until avoid_turn_at_us_, then turn until avoid_end_us_
    std::int64_t avoid_start_us_ = -1, avoid_turn_at_us_ = -1, avoid_end_us_ = -1;
    float avoid_rot_deg_s_ = 0;
    float avoid_trans_sign_ = -1;  // straight phase: -1 back off, +1 forward (escape from reversing)
    int avoid_flips_ = 0;          // bit 0: straight phase reversed, bit 1: turn reversed
    bool avoid_keep_rot_ = false;  // straight phase keeps avoid_rot_deg_s_ (a back-off while turning)
};

}  // namespace behaviors
