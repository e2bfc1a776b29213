// HAL selection from the config: [robot] port (sim, emulator, a device) x [camera] source (sim,
// sim-odometry); see the table in hal_setup.hpp. Every refusal names the keys to change.
#include "firmware/hal_setup.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace fw {

namespace {
// The simulated camera as the cycle uses it: no ground-truth labels (they are for tools and
// tests, which build their own SimCamera).
std::unique_ptr<hal::sim::SimCamera> cycle_sim_camera(hal::sim::World& world, const hal::sim::CameraSimConfig& c) {
    auto cam = std::make_unique<hal::sim::SimCamera>(world, c);
    cam->set_labels(false);
    return cam;
}
}  // namespace

void HalSet::clear() {
    camera_ = nullptr;
    base_ = nullptr;
    v4l2_.reset();
    replay_.reset();
    null_base_.reset();
    odo_camera_.reset();
    sim_base_.reset();
    sim_camera_.reset();
    stepped_.reset();
    p2os_.reset();  // zero, ENABLE 0, CLOSE while the emulator (if any) still listens
    emu_.reset();
    world_.reset();
}

bool HalSet::init(const Config& cfg_in, hal::Micros now_us, std::string& error) {
    clear();
    started_us_ = now_us;
    Config cfg = cfg_in;
    cfg.apply_camera_model();
    char buf[256];
    if (const char* e = hal::sim::check_config(cfg.sim, buf, sizeof buf)) {
        error = std::string("[sim]: ") + e;
        return false;
    }
    if (cfg.camera.source == CameraSource::replay || cfg.robot.absent()) {
        if (init_replay(cfg, now_us, error)) return true;
        clear();
        return false;
    }
    const bool odometry_camera = cfg.camera.source == CameraSource::sim_odometry;
    if (cfg.camera.source == CameraSource::v4l2 && (cfg.robot.simulated() || cfg.robot.emulated())) {
        error = "[camera] source=v4l2 with [robot] port=" + cfg.robot.port +
                ": a real camera sees the real field, not the simulated robot's; use a serial device "
                "(e.g. [robot] port=/dev/ttyS0), or check the grabber alone with tools/v4l2_probe";
        return false;
    }
    if (cfg.robot.simulated()) {
        if (odometry_camera) {
            error = "[camera] source=sim-odometry needs a serial base ([robot] port=emulator or a "
                    "device such as /dev/ttyS0); with [robot] port=sim use [camera] source=sim";
            return false;
        }
        try {
            world_ = std::make_unique<hal::sim::World>(cfg.sim.world);
            world_->reset(cfg.sim.world.seed, now_us);
            sim_camera_ = cycle_sim_camera(*world_, cfg.sim.camera);
            sim_base_ = std::make_unique<hal::sim::SimBase>(*world_, cfg.sim.base);
        } catch (const std::exception& ex) {
            error = std::string("simulated field: ") + ex.what();
            clear();
            return false;
        }
        camera_ = sim_camera_.get();
        base_ = sim_base_.get();
        return true;
    }
    if (!init_serial(cfg, now_us, error)) {
        clear();
        return false;
    }
    return true;
}

bool HalSet::init_serial(const Config& cfg, hal::Micros now_us, std::string& error) {
    const bool odometry_camera = cfg.camera.source == CameraSource::sim_odometry;
    const bool grabber = cfg.camera.source == CameraSource::v4l2;
    const bool emulated = cfg.robot.emulated();
    const std::string port_key = "[robot] port=" + cfg.robot.port;
    if (!emulated && !odometry_camera && !grabber) {
        // The simulated camera shows where the simulated robot is: refuse rather than drive a
        // real robot on pictures of another one.
        error = port_key +
                " with [camera] source=sim: the simulated robot's view is not the real robot's; use "
                "[camera] source=v4l2 (the frame grabber), [camera] source=sim-odometry (the field "
                "rendered from the real base's odometry), or [robot] port=emulator to rehearse";
        return false;
    }
    if (!cfg.loop.realtime) {
        error = port_key +
                " needs the real clock: set [loop] realtime=true or run soccer --realtime (the serial "
                "line, the driver's timeouts and the robot run on real time)";
        return false;
    }
    if (!emulated) {
        struct stat sb;
        if (stat(cfg.robot.port.c_str(), &sb) != 0) {
            error = port_key + ": " + std::strerror(errno) +
                    " (check the cable / USB adapter, dmesg, /dev/serial/by-id/; see docs/hil.md)";
            return false;
        }
        if (!S_ISCHR(sb.st_mode)) {
            error = port_key + ": not a character device (a serial port is one)";
            return false;
        }
        if (access(cfg.robot.port.c_str(), R_OK | W_OK) != 0) {
            // The driver would retry the open forever with the motors at zero: say why now.
            error = port_key + ": " + std::strerror(errno) +
                    " (serial devices belong to group dialout: sudo usermod -aG dialout $USER, then "
                    "log in again)";
            return false;
        }
    }
    hal::hil::OdometryCameraConfig oc;
    oc.start_x_cm = cfg.camera.start_x_cm;
    oc.start_y_cm = cfg.camera.start_y_cm;
    oc.start_theta_deg = cfg.camera.start_theta_deg;
    oc.ball_x_cm = cfg.camera.ball_x_cm;
    oc.ball_y_cm = cfg.camera.ball_y_cm;
    char buf[256];
    if (odometry_camera) {
        if (const char* e = hal::hil::check_config(oc, cfg.sim.world, buf, sizeof buf)) {
            error = std::string("[camera] source=sim-odometry: ") + e;
            return false;
        }
    }

    hal::p2os::P2osConfig pc;
    if (emulated) {
        emu_ = std::make_unique<hal::p2os::PioneerEmulator>(hal::p2os::EmulatorConfig{});
        if (!odometry_camera) {
            // The emulated robot moves in the simulated field, which the camera renders.
            hal::sim::WorldConfig wc = cfg.sim.world;
            wc.robot.watchdog_us = 3'600'000'000LL;  // the emulator runs the P2OS watchdog
            wc.robot.command_latency_us = 0;         // the serial line is the latency
            try {
                world_ = std::make_unique<hal::sim::World>(wc);
            } catch (const std::exception& ex) {
                error = std::string("simulated field: ") + ex.what();
                return false;
            }
            world_->reset(wc.seed, now_us);
            emu_->attach_world(world_.get());
        }
        // else: the emulator's kinematic model, a robot on a bare floor, as in the HIL set-up.
        if (!emu_->open_pty(nullptr)) {
            error = std::string("[robot] port=emulator: ") + emu_->error();
            return false;
        }
        std::snprintf(pc.port, sizeof pc.port, "%s", emu_->slave_path());
    } else {
        if (cfg.robot.port.size() >= sizeof pc.port) {
            error = port_key + ": path longer than " + std::to_string(sizeof pc.port - 1) + " characters";
            return false;
        }
        std::snprintf(pc.port, sizeof pc.port, "%s", cfg.robot.port.c_str());
    }
    pc.baud = static_cast<int>(cfg.robot.baud);
    pc.link_timeout_us = cfg.robot.link_timeout_us;
    pc.use_vel2 = cfg.robot.use_vel2;
    pc.switch_baud = static_cast<int>(cfg.robot.switch_baud);
    pc.sonar_arrays = static_cast<std::uint8_t>(cfg.robot.sonar);  // 0 off, 1 front, 2 rear, 3 both
    pc.cycle_us = cfg.loop.period_us;
    p2os_ = std::make_unique<hal::p2os::P2osDriver>(pc);
    if (!p2os_->open(now_us)) {
        error = port_key + ": " + p2os_->error();
        return false;
    }
    stepped_ = std::make_unique<hal::hil::SteppedBase>(*p2os_, emu_.get());
    base_ = stepped_.get();
    try {
        if (grabber) {
            hal::v4l2::V4l2Settings vs;
            vs.device = cfg.camera.device;
            vs.input = cfg.camera.input;
            vs.standard = static_cast<hal::v4l2::TvStandard>(cfg.camera.standard);
            vs.poll_timeout_ms = cfg.camera.poll_timeout_ms;
            vs.buffer_count = cfg.camera.buffer_count;
            vs.timestamp_offset_us = cfg.camera.timestamp_offset_us;
            v4l2_ = std::make_unique<hal::v4l2::V4l2Camera>(vs);
            // A camera that is absent now is retried by capture() with backoff (the motors stay
            // at zero meanwhile); one that can never work stops start-up.
            if (!v4l2_->open(now_us) && v4l2_->incompatible()) {
                error = std::string("[camera] source=v4l2: ") + v4l2_->last_error();
                return false;
            }
            camera_ = v4l2_.get();
        } else if (odometry_camera) {
            odo_camera_ = std::make_unique<hal::hil::OdometryCamera>(*stepped_, cfg.sim.world, cfg.sim.camera, oc);
            camera_ = odo_camera_.get();
        } else {
            sim_camera_ = cycle_sim_camera(*world_, cfg.sim.camera);
            camera_ = sim_camera_.get();
        }
    } catch (const std::exception& ex) {
        error = std::string("camera: ") + ex.what();
        return false;
    }
    return true;
}

void HalSet::shutdown(hal::Clock& clock, hal::Micros timeout_us) {
    if (!p2os_) return;
    const hal::Micros t0 = clock.now_us();
    p2os_->begin_shutdown(t0);
    while (!p2os_->done() && clock.now_us() - t0 < timeout_us) {
        clock.sleep_until_us(clock.now_us() + 10000);
        stepped_->refresh(clock.now_us());  // also lets the emulator read ENABLE 0 and CLOSE
    }
    if (emu_) emu_->step(clock.now_us());
}

}  // namespace fw
