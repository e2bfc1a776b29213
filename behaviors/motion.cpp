// Names of the behaviours, for logs, stats and the experiment tables.
#include "behaviors/motion.hpp"

namespace behaviors {

const char* behaviour_name(Behaviour b) {
    switch (b) {
        case Behaviour::none: return "none";
        case Behaviour::finding_ball: return "finding_ball";
        case Behaviour::approaching_ball: return "approaching_ball";
        case Behaviour::finding_goal: return "finding_goal";
        case Behaviour::approaching_goal: return "approaching_goal";
        case Behaviour::shooting: return "shooting";
        case Behaviour::avoiding: return "avoiding";
        case Behaviour::count: break;
    }
    return "?";
}

}  // namespace behaviors
