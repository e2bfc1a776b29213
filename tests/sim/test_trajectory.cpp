// Pins the world's trajectories bit for bit: every step's sample and truth hashed over seeded
// runs that drive free, press on walls, push, squeeze, capture, carry and shoot the ball and
// score. Recorded at 377419a, before the physics step was made cheaper (cached sin/cos, hoisted
// shape and constants, bounding tests ahead of the exact ones); those changes must not move a bit.
// The hashes are of the x86-64 build (-O2, glibc libm); other targets may round differently.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "hal/sim/rng.hpp"
#include "hal/sim/world.hpp"
#include "tests/sim/fnv.hpp"

using hal::Micros;
using hal::sim::Pose2;
using hal::sim::Rng;
using hal::sim::TrueState;
using hal::sim::World;
using hal::sim::WorldConfig;
using hal::sim::WorldSample;

namespace {

// What the runs went through, so a scenario that stopped exercising a path is noticed.
struct Coverage {
    int blocked_steps = 0, held_steps = 0, captures = 0, releases = 0, goal_cycles = 0, stuck = 0;
};

void hash_step(Fnv& h, const World& w) {
    const WorldSample& s = w.sample_at(w.now_us());
    const TrueState& t = w.truth();
    h.i(s.t_us);
    h.d(s.scene.robot.x_cm), h.d(s.scene.robot.y_cm), h.d(s.scene.robot.theta_rad);
    h.d(s.scene.ball_x_cm), h.d(s.scene.ball_y_cm);
    h.d(s.odom.x_cm), h.d(s.odom.y_cm), h.d(s.odom.theta_rad);
    h.d(s.left_cm_s), h.d(s.right_cm_s);
    h.i(s.left_stall), h.i(s.right_stall);
    h.d(t.trans_cm_s), h.d(t.rot_rad_s), h.d(t.ball_vx_cm_s), h.d(t.ball_vy_cm_s);
    h.i(t.ball_held), h.i(t.ball_in_goal), h.i(t.goals), h.i(t.first_goal_us);
    h.i(t.ball_in_play), h.i(t.blocked), h.i(t.blocked_for_us), h.i(t.stuck);
    h.i(t.command_overflows), h.i(static_cast<std::int64_t>(t.steps));
}

// One seeded run of `seconds`: random placements; kind 0 drives random setpoints, kind 1 chases
// the ball, carries it towards the goal and shoots (speed up, hard stop), kind 2 drives at the
// walls and straight lines (no turn: the heading stays put for long stretches).
std::uint64_t run(int kind, std::uint64_t seed, int seconds, Coverage& cov) {
    WorldConfig wc;
    wc.seed = seed;
    World w(wc);
    Rng r(seed * 7 + static_cast<std::uint64_t>(kind));
    auto place = [&] {
        for (int k = 0; k < 1000; ++k)
            if (w.place_robot(Pose2{-80 + 160 * r.uniform(), -50 + 100 * r.uniform(),
                                    -M_PI + 2 * M_PI * r.uniform()}))
                break;
        for (int k = 0; k < 1000; ++k) {
            const double bx = -80 + 160 * r.uniform(), by = -50 + 100 * r.uniform();
            if (World::ball_clearance(w.config(), w.truth().robot, bx, by) > 1 &&
                w.place_ball(bx, by, -60 + 120 * r.uniform(), -60 + 120 * r.uniform()))
                break;
        }
    };
    place();
    Fnv h;
    bool was_held = false;
    int shot_phase = 0;
    const Micros cycle_us = 58'824, end_us = static_cast<Micros>(seconds) * 1'000'000;
    for (Micros t = cycle_us; t <= end_us; t += cycle_us) {
        const TrueState& s = w.truth();
        double v = 0, om = 0;
        if (kind == 0) {
            v = -80 + 160 * r.uniform();
            om = -2 + 4 * r.uniform();
            if (r.uniform() < 0.05) w.command(v * 0.5, -om, t - cycle_us / 2);  // two in a cycle
        } else if (kind == 1) {
            const double c = std::cos(s.robot.theta_rad), sn = std::sin(s.robot.theta_rad);
            if (!s.ball_held) {
                const double dx = s.ball_x_cm - s.robot.x_cm, dy = s.ball_y_cm - s.robot.y_cm;
                const double bearing = std::atan2(-sn * dx + c * dy, c * dx + sn * dy);
                om = 2.5 * bearing;
                v = std::fabs(bearing) < 0.4 ? 40 : 5;
                shot_phase = 0;
            } else {
                const double bearing = std::atan2(-s.robot.y_cm, 90 - s.robot.x_cm) - s.robot.theta_rad;
                const double b = std::atan2(std::sin(bearing), std::cos(bearing));
                ++shot_phase;
                om = shot_phase < 40 ? 1.5 * b : 0;
                v = shot_phase < 25 ? 30 : shot_phase < 40 ? 75 : 0;
            }
        } else {
            const int phase = static_cast<int>((t / cycle_us) % 60);
            v = phase < 40 ? 60 : -30;
            om = phase < 25 ? 0 : phase < 40 ? 1.0 : 0;
        }
        w.command(v, om, t);
        // Several sub-cycle advances, as the executive's capture, poll and command do.
        w.advance_to(t - cycle_us / 3);
        w.advance_to(t);
        if (s.stuck) {
            ++cov.stuck;
            place();
        }
        if (r.uniform() < 0.01) place();
        h.i(t);
        hash_step(h, w);
        // Every step of the cycle, from the history ring.
        for (Micros k = t - cycle_us + 1000; k <= t; k += 1000) {
            const WorldSample& ws = w.sample_at(k);
            h.d(ws.scene.robot.x_cm), h.d(ws.scene.robot.theta_rad), h.d(ws.scene.ball_x_cm);
            h.d(ws.scene.ball_y_cm), h.d(ws.odom.x_cm), h.d(ws.odom.theta_rad);
            h.d(ws.left_cm_s), h.i(ws.right_stall);
        }
        cov.blocked_steps += s.blocked;
        cov.held_steps += s.ball_held;
        cov.captures += s.ball_held && !was_held;
        cov.releases += !s.ball_held && was_held;
        cov.goal_cycles += s.ball_in_goal;
        was_held = s.ball_held;
    }
    return h.h;
}

}  // namespace

TEST(SimTrajectory, SeededRunsMatchTheRecordedHashes) {
    static const std::uint64_t kExpected[3][3] = {
        {0x1c0a0c85f92ffd42ull, 0xcc16a084de35e679ull, 0x4db1e246a3cc80c6ull},
        {0x515e5f62cab693ceull, 0x63ec49807f483f09ull, 0xb096ccce1fa0f7c6ull},
        {0xb2422c936a52b342ull, 0xa8350c5483128f5aull, 0x3b17ba602d4fa564ull},
    };
    Coverage cov;
    for (int kind = 0; kind < 3; ++kind)
        for (int si = 0; si < 3; ++si) {
            const std::uint64_t got = run(kind, static_cast<std::uint64_t>(si * 13 + 1), 60, cov);
            EXPECT_EQ(got, kExpected[kind][si]) << "kind " << kind << " seed index " << si;
        }
    // The runs went through every path the hashes are meant to pin.
    EXPECT_GT(cov.blocked_steps, 100);
    EXPECT_GT(cov.held_steps, 100);
    EXPECT_GT(cov.captures, 5);
    EXPECT_GT(cov.releases, 5);
    EXPECT_GT(cov.goal_cycles, 5);
    EXPECT_GT(cov.stuck, 0);
}
