// The wall guard: a search's or avoid manoeuvre's turn that, played forward, brings the robot's
// outline near a wall seen before is turned the other way (GuardConfig in geometry/config.hpp).
#pragma once
#include <cstdint>

#include "behaviors/geometry/playback.hpp"
#include "behaviors/memory.hpp"
#include "behaviors/motion.hpp"
#include "vision/percept.hpp"

namespace behaviors {

// Whether the fork tips count against the walls: not near a ball about to be taken (it may lie
// against a wall or in a corner).
bool tips_count(const vision::Percept& p, const Memory& m, const GuardConfig& cfg);

struct GuardVerdict {
    bool guarded = false;      // the command is the guard's (winner: avoiding)
    Side flipped = Side::unknown;  // a turn it flipped this cycle: the side it now turns to
    float clearance_cm = 1e9f;     // the outline's clearance now
};

class WallGuard {
public:
    void reset();
    // The winner's command against the known walls; search_forced: the running search already
    // turns a side the guard chose.
    GuardVerdict check(const Playback& pb, const GuardConfig& cfg, const vision::Percept& p, const Memory& m,
                       bool search_forced, std::int64_t now_us, Behaviour& winner, MotionCommand& out);
    std::uint64_t vetoes() const { return vetoes_; }

private:
    std::int64_t until_us_ = -1;
    std::int32_t trans_mm_s_ = 0, rot_deg_s_ = 0;
    std::int64_t commit_until_us_ = -1;  // the last flip is not flipped back until then
    bool commit_left_ = false;
    std::uint64_t vetoes_ = 0;  // commands replaced (first cycle of each hold)
};

}  // namespace behaviors
