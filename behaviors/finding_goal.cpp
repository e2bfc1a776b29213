// Finding goal: the goal's remembered side at the search module's input.
#include "behaviors/finding_goal.hpp"

namespace behaviors {

SearchInput finding_goal_input(const Memory& m, const FindingGoalConfig& cfg) {
    SearchInput in;
    in.side = m.goal.side;
    in.lateral = m.goal.lateral;
    in.rot_deg_s = cfg.goal_search_rot_deg_s;
    in.goal = true;
    in.target = &m.goal;
    return in;
}

}  // namespace behaviors
