// splitmix64's output bit 63: left or right.
#include "behaviors/side_rng.hpp"

namespace behaviors {

Side SideRng::next_side() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (z >> 63) ? Side::left : Side::right;
}

}  // namespace behaviors
