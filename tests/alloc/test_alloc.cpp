// The static-memory rule, checked: after init, the firmware's whole cycle (simulated camera,
// vision, behaviours, simulated base) allocates nothing.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "tests/alloc/alloc_counter.hpp"
#include "tests/recorder/log_test_util.hpp"

namespace {

TEST(AllocCounter, SeesAnAllocation) {
    // The counter itself must work, or the zero below would prove nothing.
    alloc_counter::Scope scope;
    std::vector<int>* v = new std::vector<int>(100);
    const long n = scope.count();
    delete v;
    EXPECT_GE(n, 2);
}

void run_firmware_without_allocating(vision::ClassifierKind kind, int cycles, const char* record_dir = nullptr) {
    static fw::HalSet hal_set;
    static fw::Firmware firmware;
    hal::SimClock clock;
    fw::Config cfg;
    cfg.vision.classifier = kind;
    if (record_dir) {  // the flight recorder on: a frame every cycle, files rotating within the run
        cfg.recorder.enabled = true;
        cfg.recorder.dir = record_dir;
        cfg.recorder.frame_every = 1;
        cfg.recorder.file_bytes = 1 << 20;
    }
    std::string err;
    ASSERT_TRUE(hal_set.init(cfg, clock.now_us(), err)) << err;
    ASSERT_TRUE(firmware.init(cfg, clock, clock, hal_set.camera(), hal_set.base(), err)) << err;
    firmware.run(10, nullptr);  // warm-up cycles are part of init
    long allocations = 0;
    {
        alloc_counter::Scope scope;
        firmware.run(static_cast<std::uint64_t>(cycles), nullptr);
        allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0);
    EXPECT_EQ(firmware.executive().loop_stats().cycles, static_cast<std::uint64_t>(cycles + 10));
    // Every required stage really ran each cycle (a skipped pipeline would allocate nothing too).
    for (std::size_t i = 0; i + 1 < fw::kCycleStages; ++i)
        EXPECT_EQ(firmware.executive().stage_stats(i).time.n, static_cast<std::uint64_t>(cycles + 10))
            << fw::kCycle[i].name;
    EXPECT_TRUE(firmware.executive().canary_intact());
    if (record_dir) {
        EXPECT_TRUE(firmware.recorder().active());
        EXPECT_GT(firmware.recorder().counts().files, 5u);  // rotations happened in the counted cycles
        EXPECT_EQ(firmware.recorder().counts().records, static_cast<std::uint64_t>(2 * (cycles + 10)));
        firmware.stop();
    }
}

TEST(StaticMemory, FirmwareRuns10000CyclesWithoutAllocating) {
    run_firmware_without_allocating(vision::ClassifierKind::bruce, 10000);
}

TEST(StaticMemory, FirmwareWithTheFlightRecorderOnRunsWithoutAllocating) {
    logtest::ScratchDir dir;
    run_firmware_without_allocating(vision::ClassifierKind::bruce, 500, dir.path().c_str());
}

TEST(StaticMemory, EveryClassifierRunsWithoutAllocating) {
    run_firmware_without_allocating(vision::ClassifierKind::linear, 500);
    run_firmware_without_allocating(vision::ClassifierKind::alife, 500);
}

}  // namespace
