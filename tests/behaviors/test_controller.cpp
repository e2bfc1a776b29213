// Tests of the memory module, each behaviour on scripted percepts, and the subsumption arbiter
// (priorities, inhibition / suppression masks, avoid overriding all, determinism).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "behaviors/memory.hpp"
#include "behaviors/subsumption.hpp"
#include "tests/behaviors/thesis_tree.hpp"

using namespace behaviors;

namespace {

constexpr std::int64_t kPeriodUs = 58824;  // 17 Hz


vision::ObjectObservation object(float bearing_deg, float distance_cm) {
    vision::ObjectObservation o;
    o.seen = true;
    o.bearing_deg = bearing_deg;
    o.distance_cm = distance_cm;
    o.area_px = 40;
    o.cx = 39.5f - bearing_deg;  // roughly: left of centre for + bearings
    o.cy = 30;
    o.x0 = static_cast<std::int16_t>(o.cx - 3);
    o.x1 = static_cast<std::int16_t>(o.cx + 3);
    o.y0 = 27;
    o.y1 = 33;
    return o;
}

// The ball as the gripper holds it, as a ray cast of the default CameraModel sees a 19 cm ball in
// the sim's fork pocket: a large blob at the bottom centre of the 80x60 image.
vision::ObjectObservation held_ball() {
    vision::ObjectObservation o;
    o.seen = true;
    o.area_px = 1444;
    o.cx = 39.5f;
    o.cy = 46.8f;
    o.x0 = 9;
    o.x1 = 70;
    o.y0 = 30;
    o.y1 = 59;
    o.bearing_deg = 0;
    o.distance_cm = 31;
    return o;
}

// Line features that the thesis tree routes to "dsrRow21 > 34: 1" (collision) or to
// "dMeanLength > 12.299213: 0" (none).
vision::LineFeatures collision_line() {
    vision::LineFeatures f;
    f.sr_row2 = 50;
    return f;
}
vision::LineFeatures clear_line() {
    vision::LineFeatures f;
    f.sr_row2 = 20;
    f.phi = 0;
    f.cont_length = 100;
    f.mean_length = 20;
    return f;
}

// Scripted percepts repeat exactly, which is what a stalled robot sees; the tests of the other
// behaviours switch the camera-only stall rule off (StallEscape tests it).
// They also take the thesis's avoid rule (a collision answer always overrides); the forward
// gate has its own tests (AvoidGate).
BehaviorConfig scripted() {
    BehaviorConfig cfg;
    cfg.visual_stall_us = 0;
    cfg.avoid_min_forward_mm_s = 0;
    return cfg;
}

struct Rig {
    Controller c;
    std::int64_t now_us = 0;
    explicit Rig(const BehaviorConfig& cfg = scripted()) {
        std::string err;
        EXPECT_TRUE(c.init(cfg, thesis_tree(), err)) << err;
    }
    MotionCommand step(vision::Percept p) {
        p.t_us = now_us;
        const MotionCommand m = c.step(p, now_us);
        now_us += kPeriodUs;
        return m;
    }
};

vision::Percept nothing() { return vision::Percept{}; }
vision::Percept ball_at(float b, float d) {
    vision::Percept p;
    p.ball = object(b, d);
    return p;
}
vision::Percept holding(bool goal, float goal_bearing = 0, float goal_cm = 100) {
    vision::Percept p;
    p.ball = held_ball();
    if (goal) p.goal = object(goal_bearing, goal_cm);
    return p;
}
vision::Percept with_line(vision::Percept p, const vision::LineFeatures& f, float line_bearing = 0) {
    p.line_seen = true;
    p.line = object(line_bearing, 40);
    p.line_features = f;
    return p;
}

}  // namespace

TEST(Memory, RemembersSideAndAgeOfBallAndGoal) {
    BehaviorConfig cfg = scripted();
    Memory m;
    vision::Percept p;
    p.ball = object(20, 100);
    p.goal = object(-3, 150);
    m.update(p, 1000, cfg);
    EXPECT_EQ(m.ball.side, Side::left);
    EXPECT_EQ(m.goal.side, Side::centre);
    EXPECT_EQ(m.goal.lateral, Side::unknown);
    m.update(ball_at(-20, 100), 2000, cfg);
    EXPECT_EQ(m.ball.side, Side::right);
    EXPECT_EQ(m.goal.side, Side::centre);  // not seen: remembered
    EXPECT_FALSE(m.goal.seen_now);
    EXPECT_EQ(m.goal.age_us(5000), 4000);
    m.update(ball_at(2, 100), 3000, cfg);
    EXPECT_EQ(m.ball.side, Side::centre);
    EXPECT_EQ(m.ball.lateral, Side::right);  // a centred sighting keeps the last lateral side
    EXPECT_EQ(Memory{}.ball.age_us(10), -1);
}

TEST(Memory, ForgetsAfterForgetUsOnlyWhenSet) {
    BehaviorConfig cfg = scripted();
    Memory m;
    m.update(ball_at(20, 100), 0, cfg);
    m.update(nothing(), 100000000, cfg);
    EXPECT_EQ(m.ball.side, Side::left);  // default: never forgets
    cfg.forget_us = 1000000;
    m.update(nothing(), 100000001, cfg);
    EXPECT_EQ(m.ball.side, Side::unknown);
}

TEST(Gripper, LargeBottomCentreBlobIsHeldOthersAreNot) {
    BehaviorConfig cfg = scripted();
    EXPECT_TRUE(ball_in_gripper(held_ball(), cfg));
    vision::ObjectObservation o = held_ball();
    o.area_px = static_cast<std::int32_t>(cfg.grip_min_area_px - 1);
    EXPECT_FALSE(ball_in_gripper(o, cfg));
    o = held_ball();
    o.y1 = static_cast<std::int16_t>(59 - cfg.grip_bottom_margin_px - 1);
    EXPECT_FALSE(ball_in_gripper(o, cfg));
    o = held_ball();
    o.cx = 39.5f + cfg.grip_max_offset_px + 1;
    EXPECT_FALSE(ball_in_gripper(o, cfg));
    o = held_ball();  // 6 cm short of the pocket: as large, but its top is higher
    o.y0 = 22;
    o.area_px = 1590;
    EXPECT_FALSE(ball_in_gripper(o, cfg));
    o = held_ball();
    o.seen = false;
    EXPECT_FALSE(ball_in_gripper(o, cfg));
}

TEST(Gripper, HeldStateBridgesShortDropoutsOnly) {
    BehaviorConfig cfg = scripted();
    Memory m;
    m.update(holding(false), 0, cfg);
    EXPECT_TRUE(m.ball_held);
    m.update(nothing(), cfg.grip_hold_us, cfg);  // out of view, within the hold time
    EXPECT_TRUE(m.ball_held);
    m.update(nothing(), cfg.grip_hold_us + 1, cfg);
    EXPECT_FALSE(m.ball_held);
    m.update(holding(false), 10000000, cfg);
    EXPECT_TRUE(m.ball_held);
    m.update(ball_at(10, 80), 10000001, cfg);  // seen away from the gripper: released at once
    EXPECT_FALSE(m.ball_held);
}

TEST(FindingBall, TurnsTowardTheSideLastSeen) {
    Rig r;
    r.step(ball_at(25, 120));  // ball seen on the left
    MotionCommand m = r.step(nothing());
    EXPECT_EQ(m.active, Behaviour::finding_ball);
    EXPECT_EQ(m.trans_mm_s, 0);
    EXPECT_EQ(m.rot_deg_s, static_cast<int>(BehaviorConfig{}.ball_search_rot_deg_s));
    r.step(ball_at(-25, 120));
    m = r.step(nothing());
    EXPECT_EQ(m.rot_deg_s, -static_cast<int>(BehaviorConfig{}.ball_search_rot_deg_s));
    r.step(ball_at(1, 120));  // centred, last lateral side right
    EXPECT_LT(r.step(nothing()).rot_deg_s, 0);
}

TEST(FindingBall, UnknownSideIsASeededRandomSideKeptForTheSearch) {
    int left = 0, right = 0;
    for (int seed = 1; seed <= 40; ++seed) {
        BehaviorConfig cfg = scripted();
        cfg.seed = seed;
        Rig a(cfg), b(cfg);
        const int first = a.step(nothing()).rot_deg_s;
        EXPECT_NE(first, 0);
        for (int k = 0; k < 20; ++k) EXPECT_EQ(a.step(nothing()).rot_deg_s, first) << "changed side mid-search";
        EXPECT_EQ(b.step(nothing()).rot_deg_s, first) << "same seed, other side";
        (first > 0 ? left : right)++;
    }
    EXPECT_GT(left, 5);
    EXPECT_GT(right, 5);
}

TEST(ApproachingBall, CentresAndDrivesSlowingNearTheBall) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    MotionCommand far_left = r.step(ball_at(10, 200));
    EXPECT_EQ(far_left.active, Behaviour::approaching_ball);
    EXPECT_EQ(r.c.report().inhibited & bit(Behaviour::finding_ball), bit(Behaviour::finding_ball));
    EXPECT_GT(far_left.rot_deg_s, 0);
    EXPECT_EQ(far_left.trans_mm_s, static_cast<int>(cfg.approach_max_mm_s));
    MotionCommand right = r.step(ball_at(-10, 200));
    EXPECT_LT(right.rot_deg_s, 0);
    MotionCommand near = r.step(ball_at(0, 20));
    EXPECT_LT(near.trans_mm_s, far_left.trans_mm_s);
    EXPECT_GE(near.trans_mm_s, static_cast<int>(cfg.approach_min_mm_s));
    EXPECT_EQ(near.rot_deg_s, 0);
    MotionCommand wide = r.step(ball_at(cfg.approach_turn_only_deg + 20, 100));
    EXPECT_EQ(wide.trans_mm_s, 0);  // turn on the spot first
    EXPECT_EQ(wide.rot_deg_s, static_cast<int>(cfg.approach_max_rot_deg_s));
}

TEST(ApproachingBall, EndsWhenTheBallIsInTheGripper) {
    Rig r;
    EXPECT_EQ(r.step(ball_at(0, 15)).active, Behaviour::approaching_ball);
    EXPECT_NE(r.step(holding(false)).active, Behaviour::approaching_ball);
    EXPECT_TRUE(r.c.memory().ball_held);
}

TEST(FindingGoal, TurnsWithTheBallTowardTheGoalsLastSide) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    vision::Percept p = ball_at(0, 100);
    p.goal = object(-30, 200);  // goal seen on the right while going for the ball
    r.step(p);
    MotionCommand m = r.step(holding(false));
    EXPECT_EQ(m.active, Behaviour::finding_goal);
    EXPECT_EQ(m.rot_deg_s, -static_cast<int>(cfg.goal_search_rot_deg_s));
    EXPECT_GT(m.trans_mm_s, 0);  // still ramping down from the approach (see CarryingTheBall)
    // finding goal runs the search module on its own input: finding ball is suppressed.
    EXPECT_TRUE(r.c.report().suppressed & bit(Behaviour::finding_ball));
    EXPECT_TRUE(r.c.report().active & bit(Behaviour::finding_ball));
}

TEST(CarryingTheBall, SpeedFallsNoFasterThanHoldDecel) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    const MotionCommand approach = r.step(ball_at(0, 200));
    ASSERT_EQ(approach.trans_mm_s, static_cast<int>(cfg.approach_max_mm_s));
    // Caught: finding goal wants 0 mm/s, the command ramps down at hold_decel_mm_s2.
    int prev = approach.trans_mm_s, cycles = 0;
    while (true) {
        const MotionCommand m = r.step(holding(false));
        ASSERT_EQ(m.active, Behaviour::finding_goal);
        EXPECT_LE(m.trans_mm_s, prev);
        EXPECT_GE(m.trans_mm_s, prev - static_cast<int>(cfg.hold_decel_mm_s2 * kPeriodUs * 1e-6) - 1);
        prev = m.trans_mm_s;
        ++cycles;
        if (m.trans_mm_s == 0) break;
        ASSERT_LT(cycles, 100);
    }
    const double want_s = cfg.approach_max_mm_s / cfg.hold_decel_mm_s2;
    EXPECT_NEAR(cycles * kPeriodUs * 1e-6, want_s, 2 * kPeriodUs * 1e-6);
    // Without the ball there is no ramp: losing it stops the robot at once.
    Rig free_robot(cfg);
    free_robot.step(ball_at(0, 200));
    EXPECT_EQ(free_robot.step(nothing()).trans_mm_s, 0);
}

TEST(ApproachingGoal, TurnsUntilTheGoalIsCentredThenShoots) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    MotionCommand m = r.step(holding(true, -15, 150));
    EXPECT_EQ(m.active, Behaviour::approaching_goal);
    EXPECT_LT(m.rot_deg_s, 0);
    EXPECT_GE(-m.rot_deg_s, static_cast<int>(cfg.goal_min_rot_deg_s));
    EXPECT_LE(-m.rot_deg_s, static_cast<int>(cfg.goal_max_rot_deg_s));
    EXPECT_EQ(m.trans_mm_s, static_cast<int>(cfg.goal_creep_mm_s));
    EXPECT_TRUE(r.c.report().suppressed & bit(Behaviour::approaching_ball));
    m = r.step(holding(true, 6, 150));
    EXPECT_EQ(m.active, Behaviour::approaching_goal);
    EXPECT_GT(m.rot_deg_s, 0);
    m = r.step(holding(true, cfg.goal_centred_deg - 0.5f, 150));
    EXPECT_EQ(m.active, Behaviour::shooting);
}

TEST(Shooting, ShortShotUpTo65cmLongShotBeyondEachKicksThenStops) {
    BehaviorConfig cfg = scripted();
    auto cycles_for = [](std::int64_t us) { return static_cast<int>((us + kPeriodUs - 1) / kPeriodUs); };
    struct Case { float goal_cm; bool long_shot; };
    for (const Case c : {Case{40, false}, Case{65, false}, Case{65.5f, true}, Case{150, true}}) {
        Rig r(cfg);
        const MotionCommand first = r.step(holding(true, 0, c.goal_cm));
        ASSERT_EQ(first.active, Behaviour::shooting) << c.goal_cm;
        EXPECT_EQ(r.c.report().shot_long, c.long_shot) << c.goal_cm;
        EXPECT_EQ(first.trans_mm_s, static_cast<int>(c.long_shot ? cfg.long_shot_mm_s : cfg.short_shot_mm_s));
        EXPECT_EQ(first.rot_deg_s, 0);
        // The ball leaves: nothing in view; the kick goes on for its set time, then a stop.
        int kick = 1, brake = 0;
        while (true) {
            const MotionCommand m = r.step(nothing());
            if (m.active != Behaviour::shooting) break;
            if (m.trans_mm_s > 0) {
                EXPECT_EQ(brake, 0) << "kicked again after stopping";
                ++kick;
            } else {
                EXPECT_EQ(m.trans_mm_s, static_cast<int>(cfg.shot_brake_mm_s));
                ++brake;
            }
        }
        EXPECT_EQ(kick, cycles_for(c.long_shot ? cfg.long_shot_us : cfg.short_shot_us)) << c.goal_cm;
        EXPECT_EQ(kick + brake, cycles_for((c.long_shot ? cfg.long_shot_us : cfg.short_shot_us) + cfg.shot_brake_us));
        EXPECT_EQ(r.c.stats().long_shots, c.long_shot ? 1u : 0u);
        EXPECT_EQ(r.c.stats().short_shots, c.long_shot ? 0u : 1u);
    }
    // The abrupt increase: the shot's speed is above everything the approach behaviours command.
    EXPECT_GT(cfg.short_shot_mm_s, cfg.approach_max_mm_s);
}

TEST(Shooting, KickEndsWhenTheGoalHasComeReleaseFractionCloser) {
    BehaviorConfig cfg = scripted();
    cfg.shot_release_fraction = 0.6f;
    Rig r(cfg);
    const float start_cm = 150;
    ASSERT_EQ(r.step(holding(true, 0, start_cm)).active, Behaviour::shooting);
    EXPECT_GT(r.step(holding(true, 0, cfg.shot_release_fraction * start_cm + 1)).trans_mm_s, 0);
    const MotionCommand close = r.step(holding(true, 0, cfg.shot_release_fraction * start_cm - 1));
    EXPECT_EQ(close.active, Behaviour::shooting);
    EXPECT_EQ(close.trans_mm_s, static_cast<int>(cfg.shot_brake_mm_s));
    int brake = 1;
    while (r.step(nothing()).active == Behaviour::shooting) ++brake;
    EXPECT_EQ(brake, static_cast<int>((cfg.shot_brake_us + kPeriodUs - 1) / kPeriodUs));
    // With the fraction at 0 the kick lasts its whole time whatever the goal distance does.
    cfg.shot_release_fraction = 0;
    Rig full(cfg);
    ASSERT_EQ(full.step(holding(true, 0, 60)).active, Behaviour::shooting);
    int kick = 1;
    while (full.step(holding(true, 0, 10)).trans_mm_s > 0) ++kick;
    EXPECT_EQ(kick, static_cast<int>((cfg.short_shot_us + kPeriodUs - 1) / kPeriodUs));
}

TEST(Avoiding, CollisionOverridesEveryOtherBehaviourForItsManoeuvre) {
    BehaviorConfig cfg = scripted();
    const std::vector<vision::Percept> situations = {nothing(), ball_at(10, 100), holding(false),
                                                     holding(true, -15), holding(true, 0, 50)};
    for (const vision::Percept& s : situations) {
        Rig r(cfg);
        MotionCommand m = r.step(with_line(s, collision_line()));
        ASSERT_EQ(m.active, Behaviour::avoiding);
        EXPECT_EQ(r.c.report().tree_class, thesis_tree().class_index("1"));
        EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoid_back_mm_s));
        EXPECT_EQ(m.rot_deg_s, 0);
        const std::uint8_t others = r.c.report().active & ~bit(Behaviour::avoiding);
        EXPECT_EQ(r.c.report().inhibited & others, others);
        // The manoeuvre runs for its set time whatever the percepts say, backing off then turning.
        int back = 1, turn = 0;
        while (true) {
            m = r.step(s);
            if (m.active != Behaviour::avoiding) break;
            if (m.rot_deg_s == 0) {
                EXPECT_EQ(turn, 0) << "backed off again after turning";
                ++back;
            } else {
                // With the ball held the turn is capped (hold_max_rot_deg_s), or its stop throws it.
                const float lim = r.c.memory().ball_held ? std::min(cfg.avoid_turn_deg_s, cfg.hold_max_rot_deg_s)
                                                         : cfg.avoid_turn_deg_s;
                EXPECT_EQ(std::abs(m.rot_deg_s), static_cast<int>(lim));
                EXPECT_EQ(m.trans_mm_s, 0);
                ++turn;
            }
        }
        EXPECT_EQ(back, static_cast<int>((cfg.avoid_back_us + kPeriodUs - 1) / kPeriodUs));
        EXPECT_EQ(back + turn,
                  static_cast<int>((cfg.avoid_back_us + cfg.avoid_turn_us + kPeriodUs - 1) / kPeriodUs));
        EXPECT_EQ(r.c.stats().avoid_triggers, 1u);
    }
}

TEST(Avoiding, NoCollisionLeavesTheOthersInCharge) {
    Rig r;
    const MotionCommand m = r.step(with_line(ball_at(5, 100), clear_line()));
    EXPECT_EQ(m.active, Behaviour::approaching_ball);
    EXPECT_EQ(r.c.report().tree_class, thesis_tree().class_index("0"));
}

TEST(Avoiding, InterruptsAShotForGood) {
    BehaviorConfig cfg = scripted();
    cfg.long_shot_us = 10 * (cfg.avoid_back_us + cfg.avoid_turn_us);  // outlasts the manoeuvre
    Rig r(cfg);
    ASSERT_EQ(r.step(holding(true, 0, 150)).active, Behaviour::shooting);
    ASSERT_EQ(r.step(with_line(nothing(), collision_line())).active, Behaviour::avoiding);
    MotionCommand m;
    do m = r.step(nothing());
    while (m.active == Behaviour::avoiding);
    EXPECT_EQ(m.active, Behaviour::finding_ball);
}

TEST(Avoiding, TurnsAwayFromAnOffCentreLineElseTowardTheTarget) {
    BehaviorConfig cfg = scripted();
    auto turn_after_backing = [&](Rig& r, const vision::Percept& trigger) {
        r.step(trigger);
        MotionCommand m;
        do m = r.step(nothing());
        while (m.active == Behaviour::avoiding && m.rot_deg_s == 0);
        return m.rot_deg_s;
    };
    Rig a(cfg);
    EXPECT_LT(turn_after_backing(a, with_line(nothing(), collision_line(), 20)), 0);  // line left: go right
    Rig b(cfg);
    EXPECT_GT(turn_after_backing(b, with_line(nothing(), collision_line(), -20)), 0);
    Rig c(cfg);
    c.step(ball_at(30, 150));  // ball last seen left, line straight ahead
    EXPECT_GT(turn_after_backing(c, with_line(nothing(), collision_line(), 0)), 0);
}

TEST(Avoiding, UnroutableFeaturesAreCountedNotActedOn) {
    Rig r;
    vision::LineFeatures f = collision_line();
    f.sr_row2 = NAN;
    const MotionCommand m = r.step(with_line(ball_at(0, 100), f));
    EXPECT_EQ(m.active, Behaviour::approaching_ball);
    EXPECT_EQ(r.c.stats().tree_missing, 1u);
    EXPECT_EQ(r.c.report().tree_class, -1);
}

TEST(Arbiter, WiringPointsFromHigherToLowerLevels) {
    for (const Wire& w : kWiring) EXPECT_GT(static_cast<int>(w.from), static_cast<int>(w.to)) << w.why;
}

// Random percept streams: every cycle exactly one active level survives the wiring, it is the
// winner, it is reported, and every other active level was inhibited or suppressed.
TEST(Arbiter, ExactlyOneActiveLevelSurvivesEachCycle) {
    std::srand(7);
    Rig r;
    for (int k = 0; k < 5000; ++k) {
        vision::Percept p;
        const int kind = std::rand() % 6;
        if (kind == 1) p = ball_at(static_cast<float>(std::rand() % 60 - 30), 20 + std::rand() % 200);
        if (kind == 2) p = holding(false);
        if (kind >= 3) p = holding(true, static_cast<float>(std::rand() % 40 - 20), 30 + std::rand() % 150);
        if (std::rand() % 10 == 0) p = with_line(p, std::rand() % 2 ? collision_line() : clear_line());
        const MotionCommand m = r.step(p);
        const ArbiterReport& rep = r.c.report();
        ASSERT_NE(m.active, Behaviour::none);
        EXPECT_EQ(m.active, rep.winner);
        EXPECT_TRUE(rep.active & bit(rep.winner));
        const std::uint8_t losers = rep.active & ~bit(rep.winner);
        EXPECT_EQ((rep.inhibited | rep.suppressed) & losers, losers) << "cycle " << k;
        EXPECT_FALSE((rep.inhibited | rep.suppressed) & bit(rep.winner));
        EXPECT_LE(std::abs(m.trans_mm_s), 750);
        EXPECT_LE(std::abs(m.rot_deg_s), 100);
    }
    std::uint64_t sum = 0;
    for (int b = 0; b < kBehaviourCount; ++b) sum += r.c.stats().cycles_in[b];
    EXPECT_EQ(sum, 5000u);
    for (int b = 1; b < kBehaviourCount; ++b) EXPECT_GT(r.c.stats().cycles_in[b], 0u) << behaviour_name(static_cast<Behaviour>(b));
}

TEST(Arbiter, DeterministicForASeedAndResetReplays) {
    auto run = [](Rig& r, unsigned stream) {
        std::srand(stream);
        std::vector<int> out;
        for (int k = 0; k < 2000; ++k) {
            vision::Percept p;
            const int kind = std::rand() % 5;
            if (kind == 1) p = ball_at(static_cast<float>(std::rand() % 60 - 30), 100);
            if (kind == 2) p = holding(false);
            if (kind == 3) p = holding(true, static_cast<float>(std::rand() % 40 - 20), 100);
            if (std::rand() % 8 == 0) p = with_line(p, collision_line(), 0);
            const MotionCommand m = r.step(p);
            out.push_back(m.trans_mm_s * 1000 + m.rot_deg_s * 10 + static_cast<int>(m.active));
        }
        return out;
    };
    BehaviorConfig cfg = scripted();
    cfg.seed = 42;
    Rig a(cfg), b(cfg);
    const std::vector<int> ra = run(a, 3);
    EXPECT_EQ(ra, run(b, 3));
    a.c.reset();
    a.now_us = 0;
    EXPECT_EQ(ra, run(a, 3));
}

TEST(Arbiter, CommandsAreClampedToTheBasesLimits) {
    BehaviorConfig cfg = scripted();
    cfg.approach_max_mm_s = 2000;
    cfg.approach_max_rot_deg_s = 400;
    cfg.approach_gain_deg_s_per_deg = 50;
    Rig r(cfg);
    const MotionCommand m = r.step(ball_at(10, 300));
    EXPECT_EQ(m.trans_mm_s, 750);
    EXPECT_EQ(m.rot_deg_s, 100);
}

TEST(Controller, InitRefusesAMissingTreeOrCollisionClass) {
    Controller c;
    std::string err;
    J48Tree empty;
    EXPECT_FALSE(c.init(BehaviorConfig{}, empty, err));
    EXPECT_NE(err.find("not loaded"), std::string::npos);
    BehaviorConfig cfg = scripted();
    cfg.avoid_collision_label = "crash";
    EXPECT_FALSE(c.init(cfg, thesis_tree(), err));
    EXPECT_NE(err.find("no class 'crash'"), std::string::npos) << err;
}

TEST(StallEscape, WheelStallWhileTurningBacksOffAndTurnsTheOtherWay) {
    BehaviorConfig cfg = scripted();
    cfg.seed = 3;
    Rig r(cfg);
    r.step(ball_at(30, 150));  // ball last seen left: the search turns left
    MotionCommand m = r.step(nothing());
    ASSERT_EQ(m.active, Behaviour::finding_ball);
    ASSERT_GT(m.rot_deg_s, 0);
    const int cycles_to_escape = static_cast<int>((cfg.stall_escape_after_us + kPeriodUs - 1) / kPeriodUs);
    for (int k = 0; k < cycles_to_escape; ++k) {
        m = r.c.step(nothing(), r.now_us, true);
        r.now_us += kPeriodUs;
        EXPECT_EQ(m.active, Behaviour::finding_ball) << k;
    }
    m = r.c.step(nothing(), r.now_us, true);
    r.now_us += kPeriodUs;
    ASSERT_EQ(m.active, Behaviour::avoiding);
    EXPECT_TRUE(r.c.report().stall_escape);
    EXPECT_EQ(r.c.stats().stall_escapes, 1u);
    EXPECT_EQ(r.c.stats().avoid_triggers, 0u);
    EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoid_back_mm_s));
    do m = r.step(nothing());
    while (m.active == Behaviour::avoiding && m.rot_deg_s == 0);
    EXPECT_LT(m.rot_deg_s, 0);  // blocked turning left: escape to the right
}

TEST(StallEscape, BlockedWhileBackingOffGoesForwardInstead) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    ASSERT_EQ(r.step(with_line(nothing(), collision_line())).active, Behaviour::avoiding);
    MotionCommand m;
    for (int k = 0; k < 20; ++k) {
        m = r.c.step(nothing(), r.now_us, true);  // the back-off is blocked
        r.now_us += kPeriodUs;
        if (m.trans_mm_s > 0) break;
    }
    EXPECT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(m.trans_mm_s, static_cast<int>(cfg.avoid_back_mm_s));
}

TEST(StallEscape, NoMotionCommandedOrDisabledMeansNoEscape) {
    BehaviorConfig cfg;
    // A stall report before anything was commanded is not a stall.
    Rig r(cfg);
    EXPECT_EQ(r.c.step(holding(false), 0, true).active, Behaviour::finding_goal);
    // With both stall rules off nothing escapes, however long the wheels stall.
    cfg.stall_escape_after_us = 0;
    cfg.visual_stall_us = 0;
    Rig off(cfg);
    for (int k = 0; k < 60; ++k) {
        const MotionCommand m = off.c.step(nothing(), off.now_us, true);
        off.now_us += kPeriodUs;
        EXPECT_NE(m.active, Behaviour::avoiding);
    }
    EXPECT_EQ(off.c.stats().stall_escapes, 0u);
}

TEST(StallEscape, AnImageThatStopsMovingWhileTurningIsAStall) {
    BehaviorConfig cfg;
    cfg.stall_escape_after_us = 0;  // camera only
    // The wall line in view, not a collision for the tree, and it does not move.
    const vision::Percept still = with_line(nothing(), clear_line(), 5);
    Rig r(cfg);
    int k = 0;
    MotionCommand m;
    for (; k < 60; ++k) {
        m = r.step(still);
        if (m.active == Behaviour::avoiding) break;
    }
    ASSERT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(r.c.stats().visual_stalls, 1u);
    EXPECT_NEAR(k * kPeriodUs, cfg.visual_stall_us, 2 * kPeriodUs);
    // The same line drifting across the image as the robot turns: no stall.
    Rig moving(cfg);
    for (int j = 0; j < 60; ++j) {
        vision::Percept p = still;
        p.line.cx = static_cast<float>(10 + (j * 3) % 60);
        EXPECT_NE(moving.step(p).active, Behaviour::avoiding) << j;
    }
    // A held ball is always still in the image: alone it is no evidence of a stall.
    Rig held(cfg);
    for (int j = 0; j < 60; ++j) EXPECT_NE(held.step(holding(false)).active, Behaviour::avoiding) << j;
}

// ---- the rules added for the simulated field (docs/experiments.md) ----

TEST(Avoiding, ANearBallStraightAheadComesFirst) {
    // The collision line under a ball 40 cm ahead is the wall behind the ball: approach it.
    Rig r;
    MotionCommand m = r.step(with_line(ball_at(0, 40), collision_line()));
    EXPECT_EQ(m.active, Behaviour::approaching_ball);
    EXPECT_EQ(r.c.report().tree_class, -1);  // the tree was not asked
    // Off to the side, or farther than avoid_ball_ahead_cm, the tree decides as before.
    Rig side;
    EXPECT_EQ(side.step(with_line(ball_at(30, 40), collision_line())).active, Behaviour::avoiding);
    Rig far;
    EXPECT_EQ(far.step(with_line(ball_at(0, 100), collision_line())).active, Behaviour::avoiding);
    // Switched off (0), the thesis's rule: avoiding overrides everything.
    BehaviorConfig cfg = scripted();
    cfg.avoid_ball_ahead_cm = 0;
    Rig thesis(cfg);
    EXPECT_EQ(thesis.step(with_line(ball_at(0, 40), collision_line())).active, Behaviour::avoiding);
}

TEST(Carrying, NoTurnFasterThanTheHoldLimitWithTheBall) {
    BehaviorConfig cfg = scripted();
    cfg.goal_search_rot_deg_s = 80;  // asks for more than the fork holds
    Rig r(cfg);
    for (int i = 0; i < 5; ++i) {
        const MotionCommand m = r.step(holding(false));
        EXPECT_EQ(m.active, Behaviour::finding_goal);
        EXPECT_EQ(std::abs(m.rot_deg_s), static_cast<int>(cfg.hold_max_rot_deg_s));
    }
    // Without the ball the same search turns at its own rate.
    BehaviorConfig b = scripted();
    b.ball_search_rot_deg_s = 80;
    Rig free_robot(b);
    EXPECT_EQ(std::abs(free_robot.step(nothing()).rot_deg_s), 80);
}

TEST(FindingBall, DrivesAStraightLegAfterACircleWithoutTheBall) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    const std::int64_t circle_us =
        static_cast<std::int64_t>(360.0f / cfg.ball_search_rot_deg_s * 1e6f) + cfg.search_wander_margin_us;
    int turning = 0, straight = 0, turning_after = 0;
    for (std::int64_t t = 0; t < circle_us + cfg.search_wander_us + 2000000; t += kPeriodUs) {
        const MotionCommand m = r.step(nothing());
        ASSERT_EQ(m.active, Behaviour::finding_ball);
        if (m.trans_mm_s == 0) {
            EXPECT_EQ(std::abs(m.rot_deg_s), static_cast<int>(cfg.ball_search_rot_deg_s));
            (straight ? turning_after : turning)++;
        } else {
            EXPECT_EQ(m.trans_mm_s, static_cast<int>(cfg.search_wander_mm_s));
            EXPECT_EQ(m.rot_deg_s, 0);
            EXPECT_EQ(turning_after, 0) << "a second straight leg before another circle";
            ++straight;
        }
    }
    EXPECT_NEAR(turning * kPeriodUs, circle_us, kPeriodUs);
    EXPECT_NEAR(straight * kPeriodUs, cfg.search_wander_us, kPeriodUs);
    EXPECT_GT(turning_after, 0);
    // A ball seen restarts the count: it was just in view, turning finds it again.
    Rig seen(cfg);
    for (std::int64_t t = 0; t < circle_us - kPeriodUs; t += kPeriodUs) seen.step(nothing());
    seen.step(ball_at(60, 200));  // far to the side: approaching turns toward it
    for (int i = 0; i < 10; ++i) EXPECT_EQ(seen.step(nothing()).trans_mm_s, 0);
}

TEST(StallEscape, SlowDriftIsNoVisualStall) {
    // Backing away from a wall moves its line less than a pixel a frame; over a second that is
    // several pixels, so the image is not still.
    BehaviorConfig cfg;  // the camera-only stall rule on
    Rig r(cfg);
    for (int i = 0; i < 40; ++i) {
        vision::Percept p = with_line(nothing(), clear_line());
        p.line.cy = 20.0f + 0.4f * static_cast<float>(i);
        r.step(p);
    }
    EXPECT_EQ(r.c.stats().visual_stalls, 0u);
    // The same line standing still is one.
    Rig still(cfg);
    for (int i = 0; i < 40; ++i) still.step(with_line(nothing(), clear_line()));
    EXPECT_GE(still.c.stats().visual_stalls, 1u);
}

TEST(AvoidGate, ACollisionTakesOverWhenTheLevelBelowDrivesForward) {
    BehaviorConfig cfg = scripted();
    cfg.avoid_min_forward_mm_s = 100;
    Rig r(cfg);
    // A ball far off to the side (no ball-first rule) that the approach drives toward.
    const MotionCommand m = r.step(with_line(ball_at(12, 200), collision_line()));
    ASSERT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoid_back_mm_s));
    EXPECT_EQ(m.rot_deg_s, 0);
    EXPECT_EQ(r.c.report().inhibited & bit(Behaviour::approaching_ball), bit(Behaviour::approaching_ball));
    EXPECT_EQ(r.c.stats().avoid_triggers, 1u);
    // The whole manoeuvre: back-off then turn, as without the gate.
    int n = 1;
    while (r.step(ball_at(12, 200)).active == Behaviour::avoiding) ++n;
    EXPECT_EQ(n, static_cast<int>((cfg.avoid_back_us + cfg.avoid_turn_us + kPeriodUs - 1) / kPeriodUs));
}

TEST(AvoidGate, TurningTowardAWallOnlyBacksOffBrieflyStillTurning) {
    BehaviorConfig cfg = scripted();
    cfg.avoid_min_forward_mm_s = 100;
    cfg.avoid_turning_back_us = 600000;
    Rig r(cfg);
    // Nothing seen: finding ball turns on the spot; the first cycle picks its side.
    const MotionCommand search = r.step(nothing());
    ASSERT_EQ(search.active, Behaviour::finding_ball);
    ASSERT_EQ(search.trans_mm_s, 0);
    ASSERT_NE(search.rot_deg_s, 0);
    MotionCommand m = r.step(with_line(nothing(), collision_line()));
    ASSERT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoid_back_mm_s));
    EXPECT_EQ(m.rot_deg_s, search.rot_deg_s);
    int n = 1;
    while ((m = r.step(nothing())).active == Behaviour::avoiding) {
        EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoid_back_mm_s));
        EXPECT_EQ(m.rot_deg_s, search.rot_deg_s);
        ++n;
    }
    EXPECT_EQ(n, static_cast<int>((cfg.avoid_turning_back_us + kPeriodUs - 1) / kPeriodUs));
    // Then the search carries on the same way, and no turn phase came in between.
    EXPECT_EQ(m.active, Behaviour::finding_ball);
    EXPECT_EQ(m.rot_deg_s, search.rot_deg_s);
    // With avoid_turning_back_us = 0 a collision answer while turning changes nothing.
    cfg.avoid_turning_back_us = 0;
    Rig q(cfg);
    const MotionCommand s0 = q.step(nothing());
    for (int i = 0; i < 10; ++i) {
        const MotionCommand k = q.step(with_line(nothing(), collision_line()));
        EXPECT_EQ(k.active, Behaviour::finding_ball) << i;
        EXPECT_EQ(k.rot_deg_s, s0.rot_deg_s) << i;
    }
    EXPECT_EQ(q.c.stats().avoid_triggers, 0u);
    EXPECT_GT(q.c.stats().tree_queries, 0u);
}

TEST(AvoidGate, AShotAboutToStartIsForwardDriving) {
    BehaviorConfig cfg = scripted();
    cfg.avoid_min_forward_mm_s = 100;
    Rig r(cfg);
    ASSERT_EQ(r.step(holding(false)).active, Behaviour::finding_goal);
    // Goal centred: a shot would start now, but the tree says collision.
    const MotionCommand m = r.step(with_line(holding(true, 0, 60), collision_line()));
    EXPECT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(r.c.stats().short_shots + r.c.stats().long_shots, 0u);
}

namespace {
// A ball 60 cm ahead sitting at a wall: the wall line's lowest row is at the ball's top row.
vision::Percept ball_at_wall(float tilt_rad, float line_bottom_row) {
    vision::Percept p = ball_at(0, 60);
    p.ball.y0 = 8;
    p.line_seen = true;
    p.line = object(0, 80);
    p.line_features = clear_line();
    p.line_features.phi = tilt_rad;
    p.line_features.sr_row2 = line_bottom_row;
    return p;
}
}  // namespace

TEST(WallSquare, ABallAtATiltedWallIsApproachedOffItTowardTheWallsNormal) {
    BehaviorConfig cfg = scripted();
    // Tilt + : the robot must turn left to face the wall square, so the point in front of the
    // ball is to its right: aim right of the ball (negative turn), by at most wall_square_max_deg.
    Rig a(cfg);
    MotionCommand m = a.step(ball_at_wall(0.1f, 8));
    ASSERT_EQ(m.active, Behaviour::approaching_ball);
    EXPECT_EQ(m.rot_deg_s, static_cast<int>(std::lround(-cfg.approach_gain_deg_s_per_deg * cfg.wall_square_max_deg)));
    Rig b(cfg);
    m = b.step(ball_at_wall(-0.01f, 8));  // -0.57 deg: about 4 deg off the normal at 60 cm
    ASSERT_EQ(m.active, Behaviour::approaching_ball);
    const float angle = 0.01f * 57.29578f * (60 + 10) / cfg.wall_tilt_scale_cm;
    EXPECT_EQ(m.rot_deg_s, static_cast<int>(std::lround(cfg.approach_gain_deg_s_per_deg * cfg.wall_square_gain * angle)));
    EXPECT_GT(m.rot_deg_s, 0);
    // HALCON's -pi for a level band is level (folded), not a tilt.
    Rig c(cfg);
    EXPECT_EQ(c.step(ball_at_wall(static_cast<float>(-M_PI), 8)).rot_deg_s, 0);
}

TEST(WallSquare, NotForABallInFrontOfAFarWallNorWhenOff) {
    BehaviorConfig cfg = scripted();
    Rig far(cfg);  // the line ends 10 rows above the ball's top: the wall is well behind it
    EXPECT_EQ(far.step(ball_at_wall(0.1f, 8 - cfg.wall_ball_rows - 1)).rot_deg_s, 0);
    Rig close(cfg);  // closer than wall_square_min_cm: aim at the ball to catch it
    vision::Percept p = ball_at_wall(0.1f, 8);
    p.ball.distance_cm = cfg.wall_square_min_cm - 1;
    EXPECT_EQ(close.step(p).rot_deg_s, 0);
    cfg.wall_square_gain = 0;
    Rig off(cfg);
    EXPECT_EQ(off.step(ball_at_wall(0.1f, 8)).rot_deg_s, 0);
}

TEST(Memory, RemembersTheLastWallLineFolded) {
    BehaviorConfig cfg = scripted();
    Memory m;
    vision::Percept p;
    p.line_seen = true;
    p.line_features.phi = static_cast<float>(-M_PI) + 0.1f;  // a band tilted by 0.1 rad, HALCON's way
    p.line_features.sr_row2 = 17;
    m.update(p, 1000, cfg);
    EXPECT_TRUE(m.wall.seen_now);
    EXPECT_NEAR(m.wall.tilt_deg, 0.1f * 57.29578f, 1e-3);
    EXPECT_EQ(m.wall.bottom_row, 17);
    m.update(vision::Percept{}, 2000, cfg);
    EXPECT_FALSE(m.wall.seen_now);
    EXPECT_EQ(m.wall.last_seen_us, 1000);
    EXPECT_NEAR(m.wall.tilt_deg, 0.1f * 57.29578f, 1e-3);
}

TEST(AvoidGate, ABlockedShortBackOffBecomesAFullEscape) {
    BehaviorConfig cfg = scripted();
    cfg.avoid_min_forward_mm_s = 100;
    cfg.avoid_turning_back_us = 5 * cfg.stall_escape_after_us;  // outlasts the stall delay
    Rig r(cfg);
    const MotionCommand search = r.step(nothing());
    ASSERT_EQ(r.step(with_line(nothing(), collision_line())).trans_mm_s, -static_cast<int>(cfg.avoid_back_mm_s));
    // The wheels stall while it backs off turning: after stall_escape_after_us an escape starts,
    // driving forward (it was reversing) and turning against the blocked turn.
    MotionCommand m;
    for (int i = 0; i < 20 && !r.c.report().stall_escape; ++i) {
        vision::Percept p = nothing();
        p.t_us = r.now_us;
        m = r.c.step(p, r.now_us, true);
        r.now_us += kPeriodUs;
    }
    ASSERT_TRUE(r.c.report().stall_escape);
    EXPECT_EQ(r.c.stats().stall_escapes, 1u);
    EXPECT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(m.trans_mm_s, static_cast<int>(cfg.avoid_back_mm_s));
    // The escape's turn phase goes against the turn that was blocked.
    do m = r.step(nothing());
    while (m.active == Behaviour::avoiding && m.trans_mm_s != 0);
    ASSERT_EQ(m.active, Behaviour::avoiding);
    EXPECT_LT(static_cast<long>(m.rot_deg_s) * search.rot_deg_s, 0);
}

TEST(FindingBall, AnUnknownSideIsDrawnAwayFromTheWallLinesSide) {
    // clear_line() is no collision, so the search runs; the line leans 20 deg left or right.
    for (int seed = 1; seed <= 20; ++seed) {
        BehaviorConfig cfg = scripted();
        cfg.seed = seed;
        Rig l(cfg), r(cfg), c(cfg);
        EXPECT_LT(l.step(with_line(nothing(), clear_line(), 20)).rot_deg_s, 0) << "line left: turn right";
        EXPECT_GT(r.step(with_line(nothing(), clear_line(), -20)).rot_deg_s, 0) << "line right: turn left";
        // A centred line says nothing: the seeded random side, as with nothing in view.
        Rig plain(cfg);
        EXPECT_EQ(c.step(with_line(nothing(), clear_line(), 0)).rot_deg_s, plain.step(nothing()).rot_deg_s);
    }
    // Off: the line is ignored, so both leanings give the seeded side.
    for (int seed = 1; seed <= 20; ++seed) {
        BehaviorConfig cfg = scripted();
        cfg.seed = seed;
        cfg.search_away_from_wall = false;
        Rig l(cfg), plain(cfg);
        EXPECT_EQ(l.step(with_line(nothing(), clear_line(), 20)).rot_deg_s, plain.step(nothing()).rot_deg_s);
    }
}

TEST(AvoidGate, TurningTowardTheWallLinesSideBacksOffPerAvoidTowardWallBack) {
    for (int mode = 0; mode <= 2; ++mode) {
        BehaviorConfig cfg = scripted();
        cfg.avoid_min_forward_mm_s = 100;
        cfg.avoid_turning_back_us = 600000;
        cfg.avoid_toward_wall_back = mode;
        Rig r(cfg);
        const MotionCommand search = r.step(nothing());
        ASSERT_EQ(search.trans_mm_s, 0);
        ASSERT_NE(search.rot_deg_s, 0);
        // The line lies on the side the search turns to.
        const float toward = search.rot_deg_s > 0 ? 20.0f : -20.0f;
        const MotionCommand m = r.step(with_line(nothing(), collision_line(), toward));
        ASSERT_EQ(m.active, Behaviour::avoiding) << mode;
        EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoid_back_mm_s)) << mode;
        const int want = mode == 0 ? search.rot_deg_s : mode == 1 ? 0 : -search.rot_deg_s;
        EXPECT_EQ(m.rot_deg_s, want) << mode;
        // On the other side (the turn leaves it) every mode keeps turning.
        Rig q(cfg);
        const MotionCommand s2 = q.step(nothing());
        const MotionCommand k = q.step(with_line(nothing(), collision_line(), -toward));
        ASSERT_EQ(k.active, Behaviour::avoiding) << mode;
        EXPECT_EQ(k.rot_deg_s, s2.rot_deg_s) << mode;
    }
}
