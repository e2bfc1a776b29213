// Finding goal (thesis 3.3.1, item 4): with the ball held and the goal out of view, turn toward
// the side the goal was last seen on. Its output is the message that suppresses finding ball's
// input: the search module turns on the goal's side, slower (the ball is only held by a fixed
// gripper). INI section [behaviors.finding_goal].
#pragma once

#include "behaviors/finding_ball.hpp"
#include "behaviors/memory.hpp"

namespace behaviors {

struct FindingGoalConfig {
    float goal_search_rot_deg_s = 30.0f;
};

// Perceptual condition: the ball held, the goal not in view.
inline bool finding_goal_active(const Memory& m) { return m.ball_held && !m.goal.seen_now; }
// Output: the search module's input, the goal's remembered side.
SearchInput finding_goal_input(const Memory& m, const FindingGoalConfig& cfg);

}  // namespace behaviors
