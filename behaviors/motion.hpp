// The behaviours' output: a motion command for the base and which behaviour produced it.
#pragma once
#include <cstdint>

namespace behaviors {

enum class Behaviour : std::uint8_t {
    none = 0,
    finding_ball,
    approaching_ball,
    finding_goal,
    approaching_goal,
    shooting,
    avoiding,
    count
};

const char* behaviour_name(Behaviour b);

struct MotionCommand {
    std::int64_t t_us = 0;         // time of the percept it answers
    std::int32_t trans_mm_s = 0;   // + forward
    std::int32_t rot_deg_s = 0;    // + counter-clockwise (to the left)
    Behaviour active = Behaviour::none;
};

}  // namespace behaviors
