// The firmware's stages: thin adapters from the blackboard to the vision, behaviour and HAL code.
#include "firmware/cycle.hpp"

#include <cstdio>

#include "firmware/live_view.hpp"
#include "firmware/recorder.hpp"

namespace fw {

StageResult stage_capture(Blackboard& bb) {
    const hal::CaptureStatus s = bb.camera->capture(bb.frame, bb.clock->now_us());
    bb.capture_status = s;
    if (s == hal::CaptureStatus::ok) return StageResult::ok;
    ++bb.faults.capture[static_cast<int>(s)];
    return StageResult::fault;
}

StageResult stage_classify(Blackboard& bb) {
    if (bb.vision.classify(vision::view(bb.frame.image))) return StageResult::ok;
    ++bb.faults.bad_frames;
    return StageResult::fault;
}

StageResult stage_segment(Blackboard& bb) {
    bb.vision.segment(bb.frame.t_capture_us, bb.percept);
    return StageResult::ok;
}

StageResult stage_arbitrate(Blackboard& bb) {
    const hal::BaseState& b = bb.base_state;
    const bool stalled = b.left_stall || b.right_stall;
    behaviors::Odometry odo;
    odo.valid = b.link_ok && b.t_us > 0;
    odo.t_us = b.t_us;
    odo.x_cm = static_cast<float>(b.x_mm * 0.1);
    odo.y_cm = static_cast<float>(b.y_mm * 0.1);
    odo.th_rad = static_cast<float>(b.theta_rad);
    bb.command = bb.controller.step(bb.percept, bb.clock->now_us(), stalled, odo);
    return StageResult::ok;
}

StageResult stage_actuate(Blackboard& bb) {
    const Micros now = bb.clock->now_us();
    bb.sent.trans_mm_s = bb.command.trans_mm_s;
    bb.sent.rot_deg_s = bb.command.rot_deg_s;
    // Poll first: it reads the newest report and moves a serial link through its handshake;
    // then the setpoint goes out in the same cycle.
    hal::BaseStatus s = bb.base->poll(bb.base_state, now);
    if (s == hal::BaseStatus::ok && bb.stale_base.update(bb.base_state, now)) {
        ++bb.faults.base_stale;
        return StageResult::fault;
    }
    if (s == hal::BaseStatus::ok) s = bb.base->command(bb.sent, now);
    bb.base_status = s;
    if (s == hal::BaseStatus::ok) return StageResult::ok;
    if (s == hal::BaseStatus::link_down)
        ++bb.faults.base_link_down;
    else
        ++bb.faults.base_fault;
    return StageResult::fault;
}

// Kept for the status line out of the telemetry stage's budget: the drain gets the rest.
constexpr Micros kStatusLineUs = 100;

StageResult stage_telemetry(Blackboard& bb) {
    bb.telemetry.t_us = bb.clock->now_us();
    const std::uint64_t cycle = bb.executive ? bb.executive->trace().cycle : bb.telemetry.lines;
    if (bb.recorder && bb.recorder->active()) {
        const std::size_t self = bb.executive ? bb.executive->trace().running : 0;
        const Micros budget = static_cast<Micros>(kCycle[self < kCycleStages ? self : kCycleStages - 1].budget_us);
        bb.recorder->on_cycle(bb, bb.recorder->meter_now(), budget - kStatusLineUs);
    }
    if (bb.live) serve_live(*bb.live, bb);
    if (bb.telemetry.print && bb.telemetry.every > 0 && cycle % static_cast<std::uint64_t>(bb.telemetry.every) == 0) {
        ++bb.telemetry.lines;
        const vision::Percept& p = bb.percept;
        std::fprintf(stderr,
                     "t=%8.3f s  %-16s v=%5d mm/s w=%4d deg/s  ball %s%6.1f deg %6.1f cm  goal %s%6.1f deg %6.1f cm  line %s\n",
                     static_cast<double>(bb.telemetry.t_us) * 1e-6, behaviors::behaviour_name(bb.command.active),
                     bb.command.trans_mm_s, bb.command.rot_deg_s, p.ball.seen ? "+" : "-", p.ball.bearing_deg,
                     p.ball.distance_cm, p.goal.seen ? "+" : "-", p.goal.bearing_deg, p.goal.distance_cm,
                     p.line_seen ? "+" : "-");
    }
    return StageResult::ok;
}

void safe_state(Blackboard& bb) {
    bb.command = behaviors::MotionCommand{};
    bb.sent = hal::BaseCommand{};
    if (bb.base) bb.base->stop(bb.clock ? bb.clock->now_us() : 0);
}

}  // namespace fw
