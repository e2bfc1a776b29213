// HalSet for replay: [camera] source=replay:PATH with [robot] port=sim (the simulated base moves
// a simulated robot nobody sees; its odometry and stall bits reach the behaviours) or port=none
// (no base: commands kept and counted, never sent). Refused: a replay driving a real or emulated
// base (the frames are not that robot's view), and port=none with a live camera source.
#include <string>

#include "firmware/hal_setup.hpp"

namespace fw {

bool HalSet::init_replay(const Config& cfg, hal::Micros now_us, std::string& error) {
    if (cfg.camera.source != CameraSource::replay) {
        error = "[robot] port=none (no base) needs recorded frames: [camera] source=replay:PATH "
                "(the simulated camera needs the simulated base, port=sim; a grabber alone: tools/grab)";
        return false;
    }
    if (!cfg.robot.simulated() && !cfg.robot.absent()) {
        error = "[camera] source=replay with [robot] port=" + cfg.robot.port +
                ": recorded frames are not this robot's view; use [robot] port=none (commands "
                "kept, not sent) or port=sim";
        return false;
    }
    std::string rerr;
    std::unique_ptr<hal::replay::FrameReader> reader = hal::replay::open_reader(cfg.camera.replay_path, rerr);
    if (!reader) {
        error = "[camera] source=replay:" + cfg.camera.replay_path + ": " + rerr;
        return false;
    }
    replay_ = std::make_unique<hal::replay::ReplaySource>(std::move(reader), cfg.loop.period_us);
    camera_ = replay_.get();
    if (cfg.robot.absent()) {
        null_base_ = std::make_unique<hal::NullBase>();
        base_ = null_base_.get();
        return true;
    }
    try {
        world_ = std::make_unique<hal::sim::World>(cfg.sim.world);
        world_->reset(cfg.sim.world.seed, now_us);
        sim_base_ = std::make_unique<hal::sim::SimBase>(*world_, cfg.sim.base);
    } catch (const std::exception& ex) {
        error = std::string("simulated field: ") + ex.what();
        return false;
    }
    base_ = sim_base_.get();
    return true;
}

}  // namespace fw
