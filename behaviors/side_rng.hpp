// The one deterministic source of the "random side" the thesis's searches and the avoid
// manoeuvre draw when nothing tells them a side (splitmix64, seeded by [behaviors] seed).
#pragma once
#include <cstdint>

#include "behaviors/memory.hpp"

namespace behaviors {

class SideRng {
public:
    explicit SideRng(std::uint64_t seed = 1) : s_(seed) {}
    Side next_side();

private:
    std::uint64_t s_;
};

}  // namespace behaviors
