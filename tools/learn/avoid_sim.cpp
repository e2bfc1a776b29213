// Avoid data from the simulated field: straight drives toward the walls from random poses; each
// frame is rendered by the simulated camera, measured by the firmware's vision, and labelled by
// the simulator's own collision geometry.
#include <cmath>
#include <memory>

#include "behaviors/line_schema.hpp"
#include "firmware/config.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "tools/learn/avoid_data.hpp"
#include "tools/learn/folds.hpp"
#include "tools/learn/progress.hpp"
#include "vision/pipeline.hpp"

namespace learn {

namespace {

// How far the robot can drive straight on from p before it no longer fits the field.
double free_cm(const hal::sim::WorldConfig& w, hal::sim::Pose2 p, double max_cm) {
    const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
    for (double d = 0; d < max_cm; d += 0.5) {
        hal::sim::Pose2 q = p;
        q.x_cm += c * (d + 0.5);
        q.y_cm += s * (d + 0.5);
        if (!hal::sim::World::robot_fits(w, q)) return d;
    }
    return max_cm;
}

hal::sim::SceneState random_start(const hal::sim::WorldConfig& wc, JavaRandom& rnd) {
    hal::sim::SceneState s;
    do {
        const double x = rnd.next_double(), y = rnd.next_double(), t = rnd.next_double();
        s.robot = hal::sim::Pose2{-88 + 176 * x, -58 + 116 * y, -M_PI + 2 * M_PI * t};
    } while (!hal::sim::World::robot_fits(wc, s.robot));
    // The ball somewhere in the field, clear of the robot's start (it may hide the line).
    do {
        s.ball_x_cm = -80 + 160 * rnd.next_double();
        s.ball_y_cm = -50 + 100 * rnd.next_double();
    } while (!hal::sim::World::ball_fits(wc, s.ball_x_cm, s.ball_y_cm) ||
             hal::sim::World::ball_clearance(wc, s.robot, s.ball_x_cm, s.ball_y_cm) < 2);
    return s;
}

}  // namespace

bool collect_avoid_sim(const fw::Config& cfg_in, const AvoidSimOptions& o, Dataset& out, AvoidCounts& n,
                       std::string& error) {
    fw::Config cfg = cfg_in;
    cfg.apply_camera_model();
    cfg.sim.camera.seed = static_cast<std::uint64_t>(o.seed);
    auto world = std::make_unique<hal::sim::World>(cfg.sim.world);
    auto cam = std::make_unique<hal::sim::SimCamera>(*world, cfg.sim.camera);
    auto pipe = std::make_unique<vision::Pipeline>();
    const char* perr = nullptr;
    if (!pipe->init(cfg.vision, &perr)) {
        error = std::string("vision: ") + (perr ? perr : "init failed");
        return false;
    }
    auto frame = std::make_unique<hal::CameraFrame>();
    const hal::sim::WorldConfig& wc = cfg.sim.world;
    JavaRandom rnd(o.seed);
    Progress bar("avoid_train: simulated drives", o.paths, o.progress);
    std::int64_t index = 0;
    for (int q = 0; q < o.paths; ++q) {
        hal::sim::SceneState s = random_start(wc, rnd);
        const double c = std::cos(s.robot.theta_rad), sn = std::sin(s.robot.theta_rad);
        for (int f = 0; f < 200; ++f, ++index) {
            if (!hal::sim::World::robot_fits(wc, s.robot)) break;
            if (hal::sim::World::ball_clearance(wc, s.robot, s.ball_x_cm, s.ball_y_cm) < 1) break;
            const int cls = free_cm(wc, s.robot, 150) < o.collide_cm ? 1 : 0;
            cam->render_scene(s, index, index * cfg.loop.period_us, *frame, nullptr);
            vision::Percept p;
            pipe->process(vision::view(static_cast<const vision::CaptureImage&>(frame->image)), index, p);
            add_avoid_frame(out, n, p, cls);
            s.robot.x_cm += c * o.step_cm;
            s.robot.y_cm += sn * o.step_cm;
        }
        bar.update(q + 1);
    }
    return true;
}

}  // namespace learn
