// Per-trial conditions: drawn in their ranges from the trial's own seed only.
#include <gtest/gtest.h>

#include <cstring>

#include "firmware/conditions.hpp"

namespace {

fw::ConditionRanges full() {
    fw::ConditionRanges r;
    EXPECT_TRUE(fw::parse_condition_range("0.6:1.5", 0, r.gain));
    EXPECT_TRUE(fw::parse_condition_range("1:4", 0, r.noise_dn));
    EXPECT_TRUE(fw::parse_condition_range("20:120", 0, r.latency_ms));
    r.blur_fraction = 0.5;
    EXPECT_TRUE(fw::parse_condition_range("0.01:0.05", 0, r.slip_sigma));
    return r;
}

TEST(Conditions, RangesParseAndBadOnesAreRefused) {
    fw::ConditionRange x;
    EXPECT_TRUE(fw::parse_condition_range("3", 0, x));
    EXPECT_EQ(x.lo, 3);
    EXPECT_EQ(x.hi, 3);
    EXPECT_FALSE(fw::parse_condition_range("4:1", 0, x));
    EXPECT_FALSE(fw::parse_condition_range("-1:2", 0, x));
    EXPECT_FALSE(fw::parse_condition_range("1:", 0, x));
    EXPECT_FALSE(fw::parse_condition_range("a", 0, x));
    EXPECT_FALSE(fw::parse_condition_range("1:2x", 0, x));
}

TEST(Conditions, EachTrialsDrawDependsOnItsSeedOnlyAndStaysInRange) {
    const fw::ConditionRanges r = full();
    int blurred = 0;
    for (std::uint64_t seed = 1; seed <= 400; ++seed) {
        fw::TrialSpec a, b;
        a.seed = b.seed = seed;
        b.index = 77;  // another place in another run: the same conditions
        fw::draw_conditions(r, a);
        fw::draw_conditions(r, b);
        EXPECT_EQ(a.gain, b.gain);
        EXPECT_EQ(a.latency_us, b.latency_us);
        EXPECT_GE(a.gain, 0.6);
        EXPECT_LE(a.gain, 1.5);
        EXPECT_GE(a.read_noise_dn, 1.0);
        EXPECT_LE(a.read_noise_dn, 4.0);
        EXPECT_GE(a.latency_us, 20000);
        EXPECT_LE(a.latency_us, 120000);
        EXPECT_GE(a.slip_sigma, 0.01);
        EXPECT_LE(a.slip_sigma, 0.05);
        blurred += a.blur;
    }
    EXPECT_GT(blurred, 150);
    EXPECT_LT(blurred, 250);
    // One condition's range does not move another's draws.
    fw::ConditionRanges only_gain;
    only_gain.gain = r.gain;
    fw::TrialSpec a, b;
    a.seed = b.seed = 9;
    fw::draw_conditions(r, a);
    fw::draw_conditions(only_gain, b);
    EXPECT_EQ(a.gain, b.gain);
    EXPECT_EQ(b.read_noise_dn, -1);
    EXPECT_EQ(b.latency_us, -1);
    EXPECT_EQ(b.blur, -1);
    EXPECT_EQ(b.slip_sigma, -1);
}

TEST(Conditions, TheHeaderNamesEachRangeOrTheConfigsValue) {
    char buf[320];
    fw::describe_conditions(full(), fw::Config{}, buf, sizeof buf);
    EXPECT_NE(std::strstr(buf, "gain 0.6:1.5"), nullptr) << buf;
    EXPECT_NE(std::strstr(buf, "latency 20:120 ms"), nullptr) << buf;
    EXPECT_NE(std::strstr(buf, "motion blur on in 50% of trials"), nullptr) << buf;
    fw::describe_conditions(fw::ConditionRanges{}, fw::Config{}, buf, sizeof buf);
    EXPECT_NE(std::strstr(buf, "latency 40 ms (config)"), nullptr) << buf;
}

}  // namespace
