// The firmware's blackboard (every struct the stages pass, owned here, built once) and the cycle
// table: stage, budget, rate, required, inputs, outputs. This table is the whole cycle.
#pragma once
#include <cstdint>

#include "behaviors/j48.hpp"
#include "behaviors/motion.hpp"
#include "behaviors/subsumption.hpp"
#include "firmware/executive.hpp"
#include "firmware/stale_base.hpp"
#include "hal/frame_source.hpp"
#include "hal/robot_base.hpp"
#include "vision/percept.hpp"
#include "vision/pipeline.hpp"

namespace fw {

// Counts of what went wrong, by kind (the stats table shows which stage; these say why).
struct FaultCounts {
    std::uint64_t capture[6] = {};  // by hal::CaptureStatus
    std::uint64_t bad_frames = 0;   // frame the vision pipeline could not use
    std::uint64_t base_link_down = 0;
    std::uint64_t base_fault = 0;
    std::uint64_t base_stale = 0;   // cycles refused: the link up, its reports not advancing
};

struct Telemetry {
    Micros t_us = 0;
    std::uint64_t lines = 0;
    bool print = false;        // print status lines (on stderr)...
    std::int64_t every = 17;   // ...every this many cycles ([loop] telemetry_every)
};

class FlightRecorder;
class LiveServer;  // firmware/live_view.hpp: [viewer] socket

struct Blackboard {
    hal::Clock* clock = nullptr;        // schedule clock: stages stamp their outputs with it
    hal::FrameSource* camera = nullptr;
    hal::RobotBase* base = nullptr;

    hal::CameraFrame frame;             // capture   -> classify
    vision::Pipeline vision;            // classify  -> segment (its class map)
    vision::Percept percept;            // segment   -> arbitrate
    behaviors::J48Tree avoid_tree;
    behaviors::Controller controller;
    behaviors::MotionCommand command;   // arbitrate -> actuate
    hal::BaseState base_state;          // actuate (poll) -> arbitrate (stall bits, odometry), telemetry
    hal::BaseCommand sent;              // what actuate last commanded
    hal::CaptureStatus capture_status = hal::CaptureStatus::ok;  // capture: this cycle's outcome
    hal::BaseStatus base_status = hal::BaseStatus::ok;           // actuate: this cycle's outcome
    StaleBase stale_base;               // actuate: are the base's reports still advancing?
    FaultCounts faults;
    Telemetry telemetry;
    const ExecutiveCore* executive = nullptr;  // the cycle's trace and stats, for telemetry
    FlightRecorder* recorder = nullptr;        // null unless [recorder] enabled
    LiveServer* live = nullptr;         // telemetry serves the live viewer when set
};

StageResult stage_capture(Blackboard& bb);
StageResult stage_classify(Blackboard& bb);
StageResult stage_segment(Blackboard& bb);
StageResult stage_arbitrate(Blackboard& bb);
StageResult stage_actuate(Blackboard& bb);
StageResult stage_telemetry(Blackboard& bb);
// Motors to zero, through the base, now.
void safe_state(Blackboard& bb);

// The cycle, in order. Budgets are what each stage may take on the onboard computer (a few times
// what it takes on the x86 dev machine; docs/architecture.md has the measured figures); they add
// up to 8.0 ms of the 58,824 us period. capture covers a V4L2 dequeue + copy or, in the
// simulated field, the physics up to now and the ray-cast render. telemetry runs every cycle,
// also after a fault (the recorder's record of that cycle), and prints its status line every
// [loop] telemetry_every cycles.
inline constexpr Stage<Blackboard> kCycle[] = {
    // name        function          budget  every  required  inputs                      outputs                     after fault
    {"capture",   stage_capture,     5000,   1,     true,     "camera",                   "frame"},
    {"classify",  stage_classify,    500,    1,     true,     "frame",                    "class map"},
    {"segment",   stage_segment,     500,    1,     true,     "class map",                "percept"},
    {"arbitrate", stage_arbitrate,   500,    1,     true,     "percept, base state",      "motion command"},
    {"actuate",   stage_actuate,     1000,   1,     true,     "motion command",           "base command, base state"},
    {"telemetry", stage_telemetry,   500,    1,     false,    "percept, command, state",  "log records, status line", true},
};
inline constexpr std::size_t kCycleStages = sizeof(kCycle) / sizeof(kCycle[0]);

}  // namespace fw
