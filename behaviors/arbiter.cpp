// The arbiter: kWiring applied to the active levels.
#include "behaviors/arbiter.hpp"

namespace behaviors {

Arbitration arbitrate(std::uint8_t active) {
    Arbitration a;
    for (const Wire& w : kWiring) {
        if (!(active & bit(w.from))) continue;
        (w.link == Link::suppress ? a.suppressed : a.inhibited) |= bit(w.to);
    }
    for (int b = kBehaviourCount - 1; b > 0; --b) {
        const Behaviour beh = static_cast<Behaviour>(b);
        if ((active & bit(beh)) && !(a.inhibited & bit(beh)) && !(a.suppressed & bit(beh))) {
            a.winner = beh;
            break;
        }
    }
    return a;
}

}  // namespace behaviors
