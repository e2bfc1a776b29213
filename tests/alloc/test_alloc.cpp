// The static-memory rule, checked: after init, the firmware's cycle allocates nothing.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "firmware/firmware.hpp"
#include "tests/alloc/alloc_counter.hpp"

namespace {

TEST(AllocCounter, SeesAnAllocation) {
    // The counter itself must work, or the zero below would prove nothing.
    alloc_counter::Scope scope;
    std::vector<int>* v = new std::vector<int>(100);
    const long n = scope.count();
    delete v;
    EXPECT_GE(n, 2);
}

TEST(StaticMemory, FirmwareRuns10000CyclesWithoutAllocating) {
    static fw::Firmware firmware;
    hal::SimClock clock;
    fw::Config cfg;
    std::string err;
    ASSERT_TRUE(firmware.init(cfg, clock, clock, err)) << err;
    firmware.run(10, nullptr);  // warm-up cycles are part of init
    long allocations = 0;
    {
        alloc_counter::Scope scope;
        firmware.run(10000, nullptr);
        allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0);
    EXPECT_EQ(firmware.executive().loop_stats().cycles, 10010u);
    EXPECT_TRUE(firmware.executive().canary_intact());
}

}  // namespace
