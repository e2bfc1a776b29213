// Tests of the geometric layer's interface (behaviors/geometry/layer.hpp): the arbiter's command
// in, a command out plus a report; off without odometry or with wall_guard false.
#include <gtest/gtest.h>

#include "behaviors/geometry/layer.hpp"
#include "tests/behaviors/wall_profile.hpp"

using namespace behaviors;

namespace {

// A robot at the origin heading +x, with a wall seen straight ahead at x = wall_cm, then driving
// at it at 70 cm/s (stopping takes ~41 cm at the base's 60 cm/s^2).
struct Layer {
    GeometricLayer g;
    Memory m;
    Odometry odo;
    explicit Layer(const GeometryConfig& cfg, float wall_cm) {
        g.init(cfg);
        odo.valid = true;
        vision::Percept p;
        add_segment(p.wall, wall_cm, 50, wall_cm, -50, 30);
        g.observe(p, 0, &odo, m, false);
        // 100 ms later, 7 cm on: odometry shows 70 cm/s.
        odo.t_us = 100000;
        odo.x_cm = 7;
        vision::Percept later;
        later.t_us = 100000;
        g.observe(later, 100000, &odo, m, false);
    }
};

// A layer with valid odometry at the origin, heading th_rad, that has seen nothing yet.
struct Fresh {
    GeometricLayer g;
    Memory m;
    Odometry odo;
    explicit Fresh(const GeometryConfig& cfg, float th_rad = 0) {
        g.init(cfg);
        odo.valid = true;
        odo.th_rad = th_rad;
    }
};

MotionCommand drive(int trans, int rot) {
    MotionCommand c;
    c.trans_mm_s = trans;
    c.rot_deg_s = rot;
    return c;
}

}  // namespace

TEST(GeometricLayer, OffWithoutOdometryTheCommandPassesThroughUnchanged) {
    GeometricLayer g;
    g.init(GeometryConfig{});
    Memory m;
    g.observe(vision::Percept{}, 0, nullptr, m, false);
    EXPECT_FALSE(g.on());
    Behaviour winner = Behaviour::approaching_ball;
    MotionCommand out = drive(400, 10);
    const GeometryReport r = g.apply(vision::Percept{}, 100000, m, false, winner, out);
    EXPECT_EQ(out.trans_mm_s, 400);
    EXPECT_EQ(out.rot_deg_s, 10);
    EXPECT_EQ(winner, Behaviour::approaching_ball);
    EXPECT_FALSE(r.guarded);
    EXPECT_FALSE(r.filtered);
    EXPECT_EQ(r.wanted.trans_mm_s, 400);
    EXPECT_EQ(r.clearance_cm, 1e9f);
}

TEST(GeometricLayer, ADriveIntoAKnownWallIsChangedAndReportedAShotIsNot) {
    GeometryConfig cfg;
    Layer l(cfg, 60);  // bumper 27 cm short of the wall
    ASSERT_TRUE(l.g.on());
    EXPECT_EQ(l.g.wall_map().size(), 1);
    Behaviour winner = Behaviour::approaching_ball;
    MotionCommand out = drive(700, 0);
    const GeometryReport r = l.g.apply(vision::Percept{}, 100000, l.m, false, winner, out);
    EXPECT_TRUE(r.filtered);
    EXPECT_LT(out.trans_mm_s, 700);
    EXPECT_EQ(r.wanted.trans_mm_s, 700);  // what the behaviours wanted
    EXPECT_EQ(l.g.stats().filter_changes, 1u);
    Behaviour shot = Behaviour::shooting;
    MotionCommand kick = drive(700, 0);
    EXPECT_FALSE(l.g.apply(vision::Percept{}, 100000, l.m, false, shot, kick).filtered);
    EXPECT_EQ(kick.trans_mm_s, 700);
    GeometryConfig off = cfg;
    off.wall_guard = false;
    Layer o(off, 60);
    EXPECT_FALSE(o.g.on());
    MotionCommand same = drive(700, 0);
    Behaviour w = Behaviour::approaching_ball;
    EXPECT_FALSE(o.g.apply(vision::Percept{}, 100000, o.m, false, w, same).filtered);
    EXPECT_EQ(same.trans_mm_s, 700);
}

TEST(GeometricLayer, AFarWallLeavesTheCommandAlone) {
    GeometryConfig cfg;
    cfg.field_length_cm = 0;  // only the wall seen counts (no field inferred behind the robot)
    Layer l(cfg, 150);
    Behaviour winner = Behaviour::approaching_ball;
    MotionCommand out = drive(300, 0);
    const GeometryReport r = l.g.apply(vision::Percept{}, 100000, l.m, false, winner, out);
    EXPECT_FALSE(r.filtered);
    EXPECT_FALSE(r.guarded);
    EXPECT_EQ(out.trans_mm_s, 300);
    EXPECT_GT(r.clearance_cm, 90.0f);
}

TEST(GeometricLayer, UntilACornerIsKnownNoTurnIsFasterThanTheUnplacedRate) {
    GeometryConfig cfg;
    cfg.field_length_cm = 0;  // only the walls seen count
    cfg.safety.safety_unplaced_rot_deg_s = 25;
    Layer l(cfg, 150);  // one wall, far ahead: the field is not placed
    ASSERT_FALSE(l.g.wall_map().corner_known());
    for (int rot : {50, -50, 20}) {
        Behaviour winner = Behaviour::finding_ball;
        MotionCommand out = drive(0, rot);
        l.g.apply(vision::Percept{}, 100000, l.m, false, winner, out);
        EXPECT_EQ(out.rot_deg_s, rot > 25 ? 25 : (rot < -25 ? -25 : rot)) << rot;
    }
    Behaviour shot = Behaviour::shooting;  // a shot goes out as it is
    MotionCommand kick = drive(600, 50);
    l.g.apply(vision::Percept{}, 100000, l.m, false, shot, kick);
    EXPECT_EQ(kick.rot_deg_s, 50);
    // A second wall square to the first, 80 cm to the left: a corner, so turns go out as wanted.
    vision::Percept p;
    p.t_us = 200000;
    add_segment(p.wall, 20, 80, 120, 80, 30);
    l.odo.t_us = 200000;
    l.g.observe(p, 200000, &l.odo, l.m, false);
    ASSERT_TRUE(l.g.wall_map().corner_known());
    Behaviour winner = Behaviour::finding_ball;
    MotionCommand out = drive(0, 50);
    l.g.apply(vision::Percept{}, 200000, l.m, false, winner, out);
    EXPECT_EQ(out.rot_deg_s, 50);
    // Off (0): the turn goes out as wanted with no corner known.
    GeometryConfig off = cfg;
    off.safety.safety_unplaced_rot_deg_s = 0;
    Layer o(off, 150);
    MotionCommand fast = drive(0, -50);
    Behaviour w = Behaviour::finding_ball;
    o.g.apply(vision::Percept{}, 100000, o.m, false, w, fast);
    EXPECT_EQ(fast.rot_deg_s, -50);
}

TEST(GeometricLayer, AWholeGoalSightingPlacesTheEndWallBehindOneCutByTheEdgeDoesNot) {
    // A robot at the origin heading +x, 40 cm left of a side wall (y = -40), the goal seen
    // dead ahead 150 cm from the camera (camera_x_cm ahead of the centre): the goal point 60 cm
    // from the side wall, so the end wall behind lies 180 cm back from it. A goal whose box
    // touches the image's edge is left out: its range is off.
    auto known_after = [](bool cut, bool from_goal) {
        GeometryConfig cfg;
        cfg.field_from_goal = from_goal;
        Fresh f(cfg);
        vision::Percept p;
        add_segment(p.wall, -20, -40, 40, -40, 30);
        p.goal.seen = p.goal.range_ok = true;
        p.goal.distance_cm = 150.0f - cfg.camera_x_cm;
        p.goal.x0 = cut ? 0 : 30;
        p.goal.x1 = 50;
        p.goal.y0 = 10;
        p.goal.y1 = 20;
        f.g.observe(p, 0, &f.odo, f.m, false);
        return f.g.wall_map().known();
    };
    EXPECT_EQ(known_after(false, true), 3) << "the side wall seen, the end wall behind and the other side wall";
    EXPECT_EQ(known_after(true, true), 1) << "cut by the edge: the side wall alone";
    EXPECT_EQ(known_after(false, false), 1) << "field_from_goal off";
}

TEST(GeometricLayer, BackingIntoTheGoalMouthIsHeldOnlyWithTheRearSolid) {
    // Facing the goal's wall 20 cm ahead (x = -20, heading pi), the goal straight ahead: the
    // mouth is set on that wall. Then turned round (heading 0, standing): a back-off would take
    // the rear corners (18 cm behind the centre, 2 cm from the wall line) through the mouth.
    auto backed = [](bool rear_solid) {
        GeometryConfig cfg;
        cfg.goal_mouth_rear_solid = rear_solid;
        Fresh f(cfg, 3.14159265f);
        vision::Percept p;
        add_segment(p.wall, 20, 60, 20, -60, 30);
        p.goal.seen = p.goal.range_ok = true;
        p.goal.distance_cm = 20.0f - cfg.camera_x_cm + 5.0f;
        f.g.observe(p, 0, &f.odo, f.m, false);
        f.odo.th_rad = 0;
        for (std::int64_t t = 100000; t <= 200000; t += 100000) {
            f.odo.t_us = t;
            vision::Percept later;
            later.t_us = t;
            f.g.observe(later, t, &f.odo, f.m, false);
        }
        Behaviour winner = Behaviour::avoiding;
        MotionCommand out = drive(-200, 0);
        f.g.apply(vision::Percept{}, 200000, f.m, false, winner, out);
        return out.trans_mm_s;
    };
    EXPECT_GT(backed(true), -200) << "the rear corners keep clear of the mouth: the back-off is changed";
    EXPECT_EQ(backed(false), -200) << "the mouth open to the rear: it goes out as wanted";
}
