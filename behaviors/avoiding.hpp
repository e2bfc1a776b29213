// Avoiding (thesis 3.3.1, item 7), the horizontal layer that overrides every other behaviour:
// the C4.5 tree (Weka J48) on the wall line's features says "collision"; then a timed manoeuvre,
// back off and turn away. The same manoeuvre is the stall rules' escape (stall.hpp).
// INI section [behaviors.avoiding].
#pragma once
#include <cstdint>
#include <string>

#include "behaviors/j48.hpp"
#include "behaviors/memory.hpp"
#include "behaviors/motion.hpp"
#include "behaviors/side_rng.hpp"
#include "vision/percept.hpp"

namespace behaviors {

struct AvoidingConfig {
    std::string avoid_collision_label = "1";  // the tree's class meaning "collision" (Fig. 4.1)
    float avoid_back_mm_s = 200.0f;            // reversing speed (commanded negative)
    std::int64_t avoid_back_us = 1200000;      // ~20 cm at the base's 300 mm/s^2
    float avoid_turn_deg_s = 60.0f;
    std::int64_t avoid_turn_us = 900000;
    float avoid_line_side_deg = 8.0f;  // line centroid beyond this bearing: turn away from it
    // Tried first: the line band's inner circle (its thickest part, the nearest wall) more than
    // this many pixels off the middle column: turn away from that side (ball not held). 0 = off:
    // with 8, --random 300 --seed 7 avoided 440/557 wall situations (264/382 without) but scored
    // 250 goals (268 without); docs/experiments.md.
    float avoid_near_side_px = 0.0f;
    // The tree's label means "driving straight on meets a wall within ~22 cm". With this > 0 a
    // collision answer only starts the manoeuvre when the level below commands at least this
    // forward speed (or a shot is due): turning on the spot is left to the stall rules. 0 = the
    // thesis: a collision answer always overrides.
    float avoid_min_forward_mm_s = 100.0f;
    // ...and when the level below turns (slower than that) a collision answer only backs off for
    // this long, still turning the way it was (measured: better than backing straight), and the
    // level below carries on; 0 = it does nothing (the stall rules remain). 0.45 s with the
    // safety filter (0.6 s before it): the longer back-off, keeping the turn, swung the robot into
    // walls it had not seen (docs/experiments.md).
    std::int64_t avoid_turning_back_us = 450000;
    // ...unless the wall line's centroid lies more than avoid_line_side_deg toward the side the
    // turn goes: reversing while turning toward a wall swings the fork tips into it (the rear and
    // sides are blind). 0 = keep turning anyway (default: 1 and 2 measured, not better for
    // avoiding, docs/experiments.md), 1 = back off straight, 2 = turn the other way.
    int avoid_toward_wall_back = 0;
    // Ball first: approaching a ball seen within avoid_ball_ahead_deg of straight ahead and
    // closer than avoid_ball_ahead_cm, the tree is not asked. The ball is between the fork and
    // whatever wall is behind it, so the fork meets the ball first; a ball against a wall would
    // otherwise never be caught (the wall line below it looks like a collision). A fork that
    // does meet the wall is the stall escape's. 0 = always ask the tree (the thesis).
    float avoid_ball_ahead_cm = 90.0f;
    float avoid_ball_ahead_deg = 15.0f;
    // An escape that drives forward curves toward its turn side at this rate (a radius of about
    // 1.4 m at avoid_back_mm_s): the rear corner of a robot alongside a wall then clears it.
    float avoid_arc_deg_s = 8.0f;
};

// The tree's answer on this percept.
struct Collision {
    bool ahead = false;           // the tree says collision
    Side away = Side::unknown;    // the side the manoeuvre turns to
    std::int8_t tree_class = -1;  // -1: not asked or missing
};

struct AvoidingStats {
    std::uint64_t avoid_triggers = 0;  // manoeuvres started by the tree
    std::uint64_t stall_escapes = 0;   // manoeuvres started by a stall
    std::uint64_t tree_queries = 0;
    std::uint64_t tree_missing = 0;    // line features the tree could not route (NaN)
};

class Avoiding {
public:
    // tree must outlive this; it must have cfg.avoid_collision_label as one of its classes.
    bool init(const AvoidingConfig& cfg, const J48Tree& tree, std::string& error);
    void reset();
    const AvoidingConfig& config() const { return cfg_; }

    // Perceptual condition: a manoeuvre under way.
    bool running(std::int64_t now_us) const { return start_us_ >= 0 && now_us < end_us_; }
    // Ball first: a ball close and straight ahead (at the approach's aim) is not asked about.
    bool ball_first(const vision::Percept& p, const Memory& m, float aim_off_deg) const;
    // The tree on the line region (not while a manoeuvre runs, nor ball first); the way away.
    Collision ask(const vision::Percept& p, const Memory& m, bool ball_first, SideRng& rng, std::int64_t now_us);
    // The manoeuvre: back off (forward for an escape from reversing: last_trans_mm_s < 0) then
    // turn toward turn_to. The caller ends a running shot.
    void start(std::int64_t now_us, Side turn_to, bool escape, std::int32_t last_trans_mm_s);
    // The forward gate: the tree's collision answer while the level below commands lower_cmd.
    // Driving forward: the whole manoeuvre; turning: a short back-off that keeps the turn
    // (avoid_turning_back_us; 0: nothing). True when it took over (the caller ends a shot).
    bool take_over(const Collision& c, const vision::Percept& p, const MotionCommand& lower_cmd,
                   std::int32_t last_trans_mm_s, std::int64_t now_us);
    // A stall is due: a new escape, or the running manoeuvre's answer (reverse the straight
    // phase, turn now, turn the other way, give up). True when a new manoeuvre started.
    bool on_stall(std::int64_t now_us, std::int32_t wanted_rot_deg_s, const Memory& m, SideRng& rng,
                  std::int32_t last_trans_mm_s);
    // The wall guard flipped the turn: a back-off that keeps turning follows it.
    void follow_flip(std::int64_t now_us, std::int32_t rot_deg_s);
    // Output: straight (back, or forward curving for an escape), then the turn.
    MotionCommand command(std::int64_t now_us) const;

    float turn_deg_s() const { return rot_deg_s_; }
    bool escape() const { return escape_; }
    const AvoidingStats& stats() const { return stats_; }

private:
    AvoidingConfig cfg_;
    const J48Tree* tree_ = nullptr;
    int collision_class_ = -1;
    // back off until turn_at_us_, then turn until end_us_
    std::int64_t start_us_ = -1, turn_at_us_ = -1, end_us_ = -1;
    float rot_deg_s_ = 0;
    float trans_sign_ = -1;  // straight phase: -1 back off, +1 forward (escape from reversing)
    int flips_ = 0;          // bit 0: straight phase reversed, bit 1: turn reversed
    bool keep_rot_ = false;  // straight phase keeps rot_deg_s_ (a back-off while turning)
    bool escape_ = false;    // the running manoeuvre is a stall escape
    AvoidingStats stats_;
};

}  // namespace behaviors
