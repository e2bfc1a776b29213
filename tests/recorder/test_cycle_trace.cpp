// The executive's side of the recorder: a stage marked after_fault still runs when a required
// stage's fault ended the cycle's work, and the cycle trace says which stages ran, which faulted,
// and for how long.
#include <gtest/gtest.h>

#include "firmware/executive.hpp"

namespace {

using fw::Stage;
using fw::StageResult;

struct Ctx {
    hal::SimClock clock{500};
    bool fail = false;
    int ran[4] = {};
    fw::CycleTrace seen;  // what the last stage saw of the trace while it ran
    const fw::ExecutiveCore* ex = nullptr;
};

template <int I, hal::Micros Cost>
StageResult stage(Ctx& c) {
    ++c.ran[I];
    c.clock.advance_us(Cost);
    if (I == 3 && c.ex) c.seen = c.ex->trace();
    return I == 1 && c.fail ? StageResult::fault : StageResult::ok;
}

const Stage<Ctx> kTable[] = {
    {"a", stage<0, 10>, 100, 1, true, "-", "-"},
    {"b", stage<1, 20>, 100, 1, true, "-", "-"},
    {"c", stage<2, 30>, 100, 1, true, "-", "-"},
    {"log", stage<3, 5>, 100, 1, false, "-", "-", true},
};

TEST(CycleTrace, AfterFaultStageRunsAndTheTraceSaysWhatRan) {
    Ctx c;
    fw::Executive<Ctx> ex(kTable, 4, 10000, c.clock, c.clock, nullptr);
    c.ex = &ex;
    ex.run_cycle(c);
    EXPECT_EQ(c.seen.cycle, 0u);
    EXPECT_EQ(c.seen.ran, 0x7u);  // a, b, c before it; its own bit comes after it
    EXPECT_EQ(c.seen.running, 3u);
    EXPECT_EQ(c.seen.stage_us[2], 30);
    EXPECT_EQ(ex.trace().ran, 0xFu);
    c.fail = true;
    ex.run_cycle(c);
    EXPECT_EQ(c.ran[2], 1);  // c skipped after b's fault...
    EXPECT_EQ(c.ran[3], 2);  // ...the after_fault stage not
    EXPECT_EQ(c.seen.cycle, 1u);
    EXPECT_EQ(c.seen.deadline_us, 500 + 10000);
    EXPECT_EQ(c.seen.ran, 0x3u);
    EXPECT_EQ(c.seen.faulted, 0x2u);
    EXPECT_EQ(ex.stage_stats(2).skipped, 1u);
    EXPECT_EQ(ex.stage_stats(3).skipped, 0u);
    EXPECT_EQ(ex.loop_stats().safe_states, 1u);
}

}  // namespace
