// The control system of thesis section 3.3 (Figure 3.11): the memory module, the six behaviours
// (one module each: finding_ball, approaching_ball, finding_goal, approaching_goal, shooting,
// avoiding), the stall rules, and the subsumption wiring (arbiter.hpp) that picks the one whose
// output reaches the motors; then the geometric layer (geometry/layer.hpp) checks that command
// against the walls known. One step per percept, allocation-free.
#pragma once
#include <cstdint>
#include <string>

#include "behaviors/approaching_ball.hpp"
#include "behaviors/arbiter.hpp"
#include "behaviors/avoiding.hpp"
#include "behaviors/config.hpp"
#include "behaviors/finding_ball.hpp"
#include "behaviors/geometry/layer.hpp"
#include "behaviors/j48.hpp"
#include "behaviors/memory.hpp"
#include "behaviors/motion.hpp"
#include "behaviors/prediction.hpp"
#include "behaviors/shooting.hpp"
#include "behaviors/side_rng.hpp"
#include "behaviors/stall.hpp"
#include "vision/percept.hpp"

namespace behaviors {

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

class Controller {
public:
    // tree must outlive the controller; it must be loaded and have
    // cfg.avoiding.avoid_collision_label as one of its classes. Returns false with a message otherwise.
    bool init(const BehaviorConfig& cfg, const J48Tree& avoid_tree, std::string& error);
    // Back to the state right after init (a new trial), the random source re-seeded.
    void reset();

    // One cycle: memory, behaviours, arbitration. now_us is the cycle time; base_stalled is the
    // base's newest stall report (either wheel), false when the caller has none.
    MotionCommand step(const vision::Percept& p, std::int64_t now_us, bool base_stalled = false);
    // The same with the base's odometry: with the geometric layer on, the wall map is kept and
    // the guard and the safety filter run.
    MotionCommand step(const vision::Percept& p, std::int64_t now_us, bool base_stalled, const Odometry& odo);
    const WallMap& wall_map() const { return geometry_.wall_map(); }

    const ArbiterReport& report() const { return report_; }
    const Memory& memory() const { return memory_; }
    const ControllerStats& stats() const { return stats_; }
    const BehaviorConfig& config() const { return cfg_; }

private:
    MotionCommand step_impl(const vision::Percept& p, std::int64_t now_us, bool base_stalled, const Odometry* odo);
    // The output of the winning level's module (on its input, or the suppressing level's).
    MotionCommand command_of(Behaviour winner, const vision::Percept& p, std::int64_t now_us);
    // Approaching ball: the servo on the ball, or the way round's waypoint while it is on.
    MotionCommand approach_ball(const vision::Percept& p, std::int64_t now_us);
    // The base's limits, and carrying the ball (no hard braking, no fast turns).
    void limit(Behaviour winner, std::int64_t now_us, MotionCommand& out) const;
    void collect_stats(Behaviour winner);

    BehaviorConfig cfg_;
    Prediction prediction_;
    Memory memory_;
    SideRng rng_;
    SearchModule search_;      // finding ball's module; finding goal suppresses its input
    ApproachingBall approach_; // approaching ball's; approaching goal suppresses its input
    Shooting shooting_;
    Avoiding avoiding_;
    StallRules stall_;
    GeometricLayer geometry_;
    ArbiterReport report_;
    ControllerStats stats_;
    // The last command that went out, its time, and the last one before the safety filter.
    MotionCommand last_, wanted_;
    std::int64_t last_step_us_ = -1;
};

}  // namespace behaviors
