// Finding ball (thesis 3.3.1, item 2): turn on the spot toward the side the ball was last seen
// on, a random side when it never was. Its module, the search, also serves finding goal, whose
// output suppresses this level's input (finding_goal.hpp). INI section [behaviors.finding_ball].
#pragma once
#include <cstdint>

#include "behaviors/memory.hpp"
#include "behaviors/motion.hpp"
#include "behaviors/side_rng.hpp"

namespace behaviors {

struct FindingBallConfig {
    float ball_search_rot_deg_s = 50.0f;
    // A search that has turned a whole circle (plus search_wander_margin_us) without the target
    // in view drives straight on for search_wander_us, then turns again: from a wall or a far
    // corner the target can be out of the camera's range, or a wall cuts the turn short. The
    // avoid layer still stops the straight leg at a wall. search_wander_us = 0: turn only.
    std::int64_t search_wander_us = 1500000;
    std::int64_t search_wander_margin_us = 1000000;
    float search_wander_mm_s = 250.0f;
    // A search that must draw a random side (nothing ever seen of its target) turns away from the
    // side the wall line in view leans to (its centroid beyond the avoid layer's
    // avoid_line_side_deg), if it is in view now: a robot started next to a wall sees the corner
    // ahead on that wall's side, and turning toward it on the spot sweeps a fork tip into a wall
    // the camera cannot see. false = a random side (before).
    bool search_away_from_wall = true;
};

// The search module's input: the side to turn to, and the target's sighting.
struct SearchInput {
    Side side = Side::unknown;     // last side seen
    Side lateral = Side::unknown;  // last left/right side
    float rot_deg_s = 0;
    bool goal = false;             // the goal (finding goal's message) rather than the ball
    const Sighting* target = nullptr;
};

// Finding ball's perceptual condition: the bottom level always has an output.
inline bool finding_ball_active() { return true; }
// Its own input: the ball's remembered side.
SearchInput finding_ball_input(const Memory& m, const FindingBallConfig& cfg);

// The search: turn on the spot toward its input side. A centred last sighting means "it was
// straight ahead and is gone": turn toward the last lateral side; no side at all: a random one,
// drawn once per search so the robot does not dither. Out of sight for a whole circle of turning
// (avoid manoeuvres included): a straight leg, then at least another circle of turning.
class SearchModule {
public:
    void reset();
    // The first cycle's time (the start of a search that never saw its target).
    void note_cycle(std::int64_t now_us) {
        if (first_step_us_ < 0) first_step_us_ = now_us;
    }
    // wall_side_deg: a wall line's centroid beyond this bearing leans to its side.
    void command(const SearchInput& in, const Memory& m, const FindingBallConfig& cfg, float wall_side_deg,
                 SideRng& rng, std::int64_t now_us, MotionCommand& out);
    // After the arbiter: a search interrupted by the avoid layer keeps its source and, where it
    // had to draw a random side, continues on the side the manoeuvre turned to (away from the
    // wall, avoid_rot_deg_s); any other winner ends the search.
    void after_arbitration(Behaviour winner, float avoid_rot_deg_s);
    // The wall guard turned this search: it keeps that side until it ends.
    void force(Side s) { forced_ = s; }
    bool forced() const { return forced_ != Side::unknown; }

private:
    Side drawn_ = Side::unknown;    // the random side drawn for the current search
    Side forced_ = Side::unknown;
    int source_ = -1;               // 0 ball, 1 goal: a new source draws a new side
    std::int64_t since_us_ = -1;    // start of the current turn of the search
    std::int64_t wander_until_us_ = -1;  // straight leg until then
    std::int64_t first_step_us_ = -1;
};

}  // namespace behaviors
