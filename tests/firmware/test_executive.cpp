// Executive tests in simulated time: stub stages advance the clock by set costs (Betaflight's
// method) and the tests check budgets, overruns, slips, shedding, drift, faults and the canary.
#include <gtest/gtest.h>

#include "firmware/executive.hpp"

namespace {

using fw::Stage;
using fw::StageResult;
using hal::Micros;

struct Bench {
    hal::SimClock clock{1000};  // start at a non-zero time: nothing may assume t0 = 0
    Micros cost_us[4] = {0, 0, 0, 0};
    StageResult result[4] = {StageResult::ok, StageResult::ok, StageResult::ok, StageResult::ok};
    int ran[4] = {0, 0, 0, 0};
    Micros started_at[4] = {0, 0, 0, 0};
    int safe_calls = 0;
    std::uint64_t order = 0;  // digits of stage indexes in run order
};

template <int I>
StageResult stub(Bench& b) {
    ++b.ran[I];
    b.started_at[I] = b.clock.now_us();
    b.order = b.order * 10 + (I + 1);
    b.clock.advance_us(b.cost_us[I]);
    return b.result[I];
}

void safe(Bench& b) { ++b.safe_calls; }

constexpr Micros kPeriod = 58824;

const Stage<Bench> kTable[] = {
    {"capture", stub<0>, 2000, 1, true, "-", "frame"},
    {"classify", stub<1>, 5000, 1, true, "frame", "map"},
    {"actuate", stub<2>, 1000, 1, true, "map", "cmd"},
    {"telemetry", stub<3>, 3000, 4, false, "stats", "log"},
};

fw::Executive<Bench> make(Bench& b) {
    return fw::Executive<Bench>(kTable, 4, kPeriod, b.clock, b.clock, safe);
}

TEST(Executive, RunsStagesInTableOrderAndHonoursRateDivider) {
    Bench b;
    auto ex = make(b);
    ex.run(b, 8, nullptr);
    EXPECT_EQ(b.ran[0], 8);
    EXPECT_EQ(b.ran[1], 8);
    EXPECT_EQ(b.ran[2], 8);
    EXPECT_EQ(b.ran[3], 2);  // cycles 0 and 4
    EXPECT_EQ(ex.stage_stats(3).time.n, 2u);
    Bench one;
    auto ex1 = make(one);
    ex1.run_cycle(one);
    EXPECT_EQ(one.order, 1234u);
}

TEST(Executive, CyclesStartOnAbsoluteDeadlines) {
    Bench b;
    b.cost_us[0] = 700;
    b.cost_us[1] = 3000;
    auto ex = make(b);
    for (int i = 0; i < 5; ++i) {
        ex.run_cycle(b);
        EXPECT_EQ(b.started_at[0], 1000 + i * kPeriod) << "cycle " << i;
    }
    EXPECT_EQ(ex.loop_stats().deadline_misses, 0u);
    EXPECT_EQ(ex.loop_stats().latency.max_us, 0);
}

TEST(Executive, MeasuresStageTimesAndCountsOverruns) {
    Bench b;
    auto ex = make(b);
    b.cost_us[1] = 4000;
    ex.run_cycle(b);
    b.cost_us[1] = 6000;  // budget 5000
    ex.run_cycle(b);
    b.cost_us[1] = 5000;  // exactly the budget is not an overrun
    ex.run_cycle(b);
    const auto& s = ex.stage_stats(1);
    EXPECT_EQ(s.time.n, 3u);
    EXPECT_EQ(s.time.min_us, 4000);
    EXPECT_EQ(s.time.max_us, 6000);
    EXPECT_DOUBLE_EQ(s.time.mean_us(), 5000.0);
    EXPECT_EQ(s.overruns, 1u);
    EXPECT_EQ(ex.loop_stats().compute.max_us, 6000);
}

TEST(Executive, OverrunSlipsByWholePeriodsAndKeepsPhase) {
    Bench b;
    auto ex = make(b);
    ex.run_cycle(b);                    // cycle 0 at 1000
    b.cost_us[1] = 2 * kPeriod + 100;   // cycle 1 runs into the periods of cycles 2 and 3
    ex.run_cycle(b);
    b.cost_us[1] = 0;
    ex.run_cycle(b);
    EXPECT_EQ(ex.loop_stats().deadline_misses, 1u);
    EXPECT_EQ(ex.loop_stats().slips, 2u);
    // Phase kept: the next cycle starts on the original grid, four periods after the first.
    EXPECT_EQ(b.started_at[0], 1000 + 4 * kPeriod);
}

TEST(Executive, OverrunShorterThanAPeriodIsAMissWithOneSlip) {
    Bench b;
    auto ex = make(b);
    b.cost_us[1] = kPeriod + 1;
    ex.run_cycle(b);
    EXPECT_EQ(ex.loop_stats().deadline_misses, 1u);
    EXPECT_EQ(ex.loop_stats().slips, 1u);
    b.cost_us[1] = 0;
    ex.run_cycle(b);
    EXPECT_EQ(b.started_at[0], 1000 + 2 * kPeriod);
}

TEST(Executive, WorkEndingExactlyOnTheDeadlineIsNoMiss) {
    Bench b;
    auto ex = make(b);
    b.cost_us[1] = kPeriod;
    ex.run_cycle(b);
    EXPECT_EQ(ex.loop_stats().deadline_misses, 0u);
    ex.run_cycle(b);
    EXPECT_EQ(b.started_at[0], 1000 + kPeriod);
}

TEST(Executive, OptionalStageIsShedWhenItsBudgetDoesNotFit) {
    Bench b;
    auto ex = make(b);
    b.cost_us[1] = kPeriod - 3500;  // leaves 3500 - 0 after actuate(0): telemetry needs 3000: fits
    ex.run_cycle(b);
    EXPECT_EQ(b.ran[3], 1);
    EXPECT_EQ(ex.stage_stats(3).shed, 0u);
    for (int i = 0; i < 3; ++i) ex.run_cycle(b);  // cycles 1-3: telemetry not due
    b.cost_us[1] = kPeriod - 2000;  // 2000 left < 3000 budget: shed
    ex.run_cycle(b);
    EXPECT_EQ(b.ran[3], 1);
    EXPECT_EQ(ex.stage_stats(3).shed, 1u);
    // Required stages are never shed, however late.
    EXPECT_EQ(b.ran[2], 5);
}

TEST(Executive, RequiredStageFaultCommandsSafeStateAndSkipsTheRest) {
    Bench b;
    auto ex = make(b);
    b.result[1] = StageResult::fault;
    ex.run_cycle(b);
    EXPECT_EQ(b.safe_calls, 1);
    EXPECT_EQ(b.ran[2], 0);
    EXPECT_EQ(ex.stage_stats(1).faults, 1u);
    EXPECT_EQ(ex.stage_stats(2).skipped, 1u);
    EXPECT_EQ(ex.stage_stats(3).skipped, 1u);
    EXPECT_EQ(ex.loop_stats().safe_states, 1u);
    b.result[1] = StageResult::ok;
    ex.run_cycle(b);  // the next cycle runs normally again
    EXPECT_EQ(b.ran[2], 1);
    EXPECT_EQ(b.safe_calls, 1);
}

TEST(Executive, OptionalStageFaultIsCountedWithoutSafeState) {
    Bench b;
    auto ex = make(b);
    b.result[3] = StageResult::fault;
    ex.run_cycle(b);
    EXPECT_EQ(ex.stage_stats(3).faults, 1u);
    EXPECT_EQ(b.safe_calls, 0);
}

TEST(Executive, NoDriftOver100000Cycles) {
    Bench b;
    b.cost_us[0] = 17;   // odd costs that do not divide the period
    b.cost_us[1] = 4999;
    b.cost_us[2] = 3;
    auto ex = make(b);
    ex.run(b, 100000, nullptr);
    EXPECT_EQ(ex.loop_stats().cycles, 100000u);
    EXPECT_EQ(ex.loop_stats().deadline_misses, 0u);
    EXPECT_EQ(b.started_at[0], 1000 + 99999 * kPeriod);
    EXPECT_EQ(ex.next_deadline_us(), 1000 + 100000 * kPeriod);
    EXPECT_TRUE(ex.canary_intact());
}

TEST(Executive, StopFlagEndsTheRun) {
    Bench b;
    auto ex = make(b);
    volatile std::sig_atomic_t stop = 0;
    ex.run(b, 3, &stop);
    stop = 1;
    ex.run(b, 0, &stop);  // 0 = unbounded, but stop is set
    EXPECT_EQ(ex.loop_stats().cycles, 3u);
}

TEST(Executive, WakeUpLatencyIsMeasuredAgainstTheDeadline) {
    // A clock whose sleeps overshoot by 40 us, as a loaded real machine does.
    struct LateClock : hal::Clock {
        Micros t = 0;
        Micros now_us() override { return t; }
        void sleep_until_us(Micros d) override {
            if (d > t) t = d + 40;
        }
    };
    struct Ctx {};
    LateClock clk;
    const Stage<Ctx> table[] = {{"noop", [](Ctx&) { return StageResult::ok; }, 10, 1, true, "-", "-"}};
    fw::Executive<Ctx> ex(table, 1, 1000, clk, clk, nullptr);
    Ctx c;
    ex.run(c, 10, nullptr);
    EXPECT_EQ(ex.loop_stats().latency.min_us, 0);   // the first cycle starts at once
    EXPECT_EQ(ex.loop_stats().latency.max_us, 40);
    EXPECT_EQ(ex.loop_stats().deadline_misses, 0u);
}

TEST(Executive, RejectsATableLargerThanItsCapacity) {
    Bench b;
    fw::Executive<Bench> ex(kTable, fw::kMaxStages + 1, kPeriod, b.clock, b.clock, safe);
    EXPECT_FALSE(ex.valid());
    EXPECT_TRUE(make(b).valid());
}

TEST(Histogram, BucketsArePowersOfTwo) {
    EXPECT_EQ(fw::Histogram::bucket_of(0), 0);
    EXPECT_EQ(fw::Histogram::bucket_of(1), 1);
    EXPECT_EQ(fw::Histogram::bucket_of(2), 2);
    EXPECT_EQ(fw::Histogram::bucket_of(3), 2);
    EXPECT_EQ(fw::Histogram::bucket_of(4), 3);
    EXPECT_EQ(fw::Histogram::bucket_of(1023), 10);
    EXPECT_EQ(fw::Histogram::bucket_of(1024), 11);
    EXPECT_EQ(fw::Histogram::bucket_of(Micros{1} << 40), fw::Histogram::kBuckets - 1);
    fw::Histogram h;
    for (int i = 0; i < 99; ++i) h.add(10);  // bucket [8, 16)
    h.add(5000);                              // bucket [4096, 8192)
    EXPECT_EQ(h.quantile_upper_us(0.5), 16);
    EXPECT_EQ(h.quantile_upper_us(0.99), 16);
    EXPECT_EQ(h.quantile_upper_us(1.0), 8192);
}

TEST(Executive, StatsTablePrintsOneLinePerStage) {
    Bench b;
    auto ex = make(b);
    ex.run(b, 4, nullptr);
    char buf[4096] = {};
    std::FILE* f = fmemopen(buf, sizeof buf, "w");
    fw::print_stats(ex, f);
    std::fclose(f);
    const std::string s = buf;
    EXPECT_NE(s.find("STAGE"), std::string::npos);
    for (const char* name : {"capture ", "classify ", "actuate ", "telemetry ", "LOOP ", "WAKE "})
        EXPECT_NE(s.find(name), std::string::npos) << name;
    EXPECT_NE(s.find("deadline misses 0, slips 0"), std::string::npos);
}

}  // namespace
