// The subsumption wiring of thesis section 3.3 (inhibition on outputs, suppression on inputs) as
// one const table, and the arbiter that applies it to the levels active this cycle.
#pragma once
#include <cstdint>

#include "behaviors/motion.hpp"

namespace behaviors {

constexpr int kBehaviourCount = static_cast<int>(Behaviour::count);
constexpr std::uint8_t bit(Behaviour b) { return static_cast<std::uint8_t>(1u << static_cast<unsigned>(b)); }

// The thesis's two ways a higher level subsumes a lower one (section 2.3.2):
//  inhibit:  the higher level's output is connected to the lower one's output; while the higher
//            level is active the lower one's output is blocked.
//  suppress: the higher level's output is connected to the lower one's input; while the higher
//            level is active its message replaces the lower one's normal input (the lower
//            module runs on it, and what comes out is the higher level's command).
enum class Link : std::uint8_t { inhibit, suppress };

struct Wire {
    Behaviour from;  // the subsuming (higher) level
    Behaviour to;    // the subsumed (lower) level
    Link link;
    const char* why;
};

// Levels, lowest first: finding ball, approaching ball, finding goal, approaching goal, shooting
// (the vertical stack), then avoiding (the horizontal layer that overrides all of them).
// Finding goal runs finding ball's turn-on-the-spot module (search) on its own input, and
// approaching goal runs approaching ball's centring module (servo) on its own.
inline constexpr Wire kWiring[] = {
    {Behaviour::approaching_ball, Behaviour::finding_ball, Link::inhibit, "ball in view: stop searching"},
    {Behaviour::finding_goal, Behaviour::finding_ball, Link::suppress,
     "ball held: the goal's remembered side replaces the ball's at the search module's input"},
    {Behaviour::approaching_goal, Behaviour::approaching_ball, Link::suppress,
     "ball held, goal in view: the goal's bearing replaces the ball's at the servo's input"},
    {Behaviour::approaching_goal, Behaviour::finding_ball, Link::inhibit, "goal in view: stop searching"},
    {Behaviour::shooting, Behaviour::approaching_goal, Link::inhibit, "shot under way"},
    {Behaviour::shooting, Behaviour::finding_goal, Link::inhibit, "shot under way"},
    {Behaviour::shooting, Behaviour::approaching_ball, Link::inhibit, "shot under way"},
    {Behaviour::shooting, Behaviour::finding_ball, Link::inhibit, "shot under way"},
    {Behaviour::avoiding, Behaviour::shooting, Link::inhibit, "collision ahead"},
    {Behaviour::avoiding, Behaviour::approaching_goal, Link::inhibit, "collision ahead"},
    {Behaviour::avoiding, Behaviour::finding_goal, Link::inhibit, "collision ahead"},
    {Behaviour::avoiding, Behaviour::approaching_ball, Link::inhibit, "collision ahead"},
    {Behaviour::avoiding, Behaviour::finding_ball, Link::inhibit, "collision ahead"},
};

struct Arbitration {
    Behaviour winner = Behaviour::none;
    std::uint8_t inhibited = 0;   // levels whose output a higher level blocked
    std::uint8_t suppressed = 0;  // levels whose input a higher level replaced
};

// The wiring applied to the active levels (bit(Behaviour) masks); the winner is the highest
// active level whose output is neither blocked nor taken over.
Arbitration arbitrate(std::uint8_t active);

}  // namespace behaviors
