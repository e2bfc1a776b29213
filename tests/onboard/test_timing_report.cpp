// The timing report: fine histogram edges and quantiles, and the per-cycle sampler against a
// whole firmware whose measuring clock advances a fixed step per reading (so every stage's time
// is known exactly), with the table and the JSON written.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "firmware/timing_report.hpp"
#include "hal/clock.hpp"

namespace {

using fw::FineHistogram;

TEST(FineHistogram, BucketsAreOneMicrosecondToTwoMillisecondsThenCoarser) {
    EXPECT_EQ(FineHistogram::bucket_of(0), 0);
    EXPECT_EQ(FineHistogram::bucket_of(1999), 1999);
    EXPECT_EQ(FineHistogram::bucket_of(2000), 2000);
    EXPECT_EQ(FineHistogram::bucket_of(2009), 2000);
    EXPECT_EQ(FineHistogram::bucket_of(2010), 2001);
    EXPECT_EQ(FineHistogram::lower_us(2001), 2010);
    EXPECT_EQ(FineHistogram::lower_us(FineHistogram::bucket_of(20000)), 20000);
    EXPECT_EQ(FineHistogram::upper_us(FineHistogram::bucket_of(20000)), 20100);
    EXPECT_EQ(FineHistogram::lower_us(FineHistogram::bucket_of(250000)), 250000);
    EXPECT_EQ(FineHistogram::upper_us(FineHistogram::bucket_of(250000)), 251000);
    EXPECT_EQ(FineHistogram::bucket_of(1999999), FineHistogram::kBuckets - 2);
    EXPECT_EQ(FineHistogram::bucket_of(2000000), FineHistogram::kBuckets - 1);
    EXPECT_EQ(FineHistogram::bucket_of(-5), 0);
    // Every bucket's upper edge is the next one's lower edge.
    for (int b = 0; b + 1 < FineHistogram::kBuckets; ++b)
        ASSERT_EQ(FineHistogram::upper_us(b), FineHistogram::lower_us(b + 1)) << b;
}

TEST(FineHistogram, QuantilesAreExactBelowTwoMilliseconds) {
    static FineHistogram h;
    for (int i = 1; i <= 1000; ++i) h.add(i);  // 1..1000 us
    EXPECT_EQ(h.min_us(), 1);
    EXPECT_EQ(h.max_us(), 1000);
    EXPECT_EQ(h.quantile_us(0.5), 500);
    EXPECT_EQ(h.quantile_us(0.99), 990);
    EXPECT_EQ(h.quantile_us(0.999), 999);
    EXPECT_EQ(h.quantile_us(1.0), 1000);
    EXPECT_DOUBLE_EQ(h.mean_us(), 500.5);
}

TEST(FineHistogram, CoarseQuantilesAreTheBucketsLastValueAndNeverAboveTheMaximum) {
    static FineHistogram h;
    for (int i = 0; i < 998; ++i) h.add(100);
    h.add(5003);   // in [5000, 5010)
    h.add(70042);  // in [70000, 70100)
    EXPECT_EQ(h.quantile_us(0.5), 100);
    EXPECT_EQ(h.quantile_us(0.999), 5009);  // the 999th sample's bucket, upper edge - 1
    EXPECT_EQ(h.quantile_us(1.0), 70042);   // capped at the maximum
    h.add(-3);
    EXPECT_EQ(h.negative(), 1u);
    EXPECT_EQ(h.min_us(), -3);
}

// Each reading is `step` us after the last: a stage that reads the clock twice (the executive's
// start and end) takes exactly `step` us, whatever the machine.
class StepClock final : public hal::Clock {
public:
    explicit StepClock(hal::Micros step) : step_(step) {}
    hal::Micros now_us() override { return t_ += step_; }
    void sleep_until_us(hal::Micros) override {}

private:
    hal::Micros step_, t_ = 0;
};

TEST(TimingRecorder, SamplesEveryCycleOfTheWholeFirmwareAndWritesTableAndJson) {
    static fw::HalSet hs;
    static fw::Firmware firmware;
    hal::SimClock schedule;
    StepClock meter(7);
    fw::Config cfg;
    std::string err;
    ASSERT_TRUE(hs.init(cfg, schedule.now_us(), err)) << err;
    ASSERT_TRUE(firmware.init(cfg, schedule, meter, hs.camera(), hs.base(), err)) << err;
    static fw::TimingRecorder rec;
    rec.attach(firmware.executive());
    firmware.set_cycle_hook([](void*) { rec.sample(); }, nullptr);
    firmware.run(170, nullptr);
    EXPECT_EQ(rec.cycles(), 170u);
    for (std::size_t i = 0; i < fw::kCycleStages; ++i) {
        const fw::FineHistogram& h = rec.stage(i);
        const bool every = fw::kCycle[i].rate_divider == 1;
        EXPECT_EQ(h.total(), every ? 170u : 170u / fw::kCycle[i].rate_divider) << fw::kCycle[i].name;
        EXPECT_EQ(h.min_us(), 7) << fw::kCycle[i].name;
        EXPECT_EQ(h.max_us(), 7) << fw::kCycle[i].name;
    }
    // Work per cycle: 7 us for each stage that runs every cycle (7 more in a cycle where one on a
    // divider runs too); onboard = that minus capture.
    int every_cycle = 0, divided = 0;
    for (std::size_t i = 0; i < fw::kCycleStages; ++i) (fw::kCycle[i].rate_divider == 1 ? every_cycle : divided)++;
    EXPECT_EQ(rec.loop().min_us(), 7 * every_cycle);
    EXPECT_EQ(rec.loop().max_us(), 7 * (every_cycle + divided));
    EXPECT_EQ(rec.onboard().min_us(), 7 * (every_cycle - 1));
    EXPECT_EQ(rec.onboard().max_us(), 7 * (every_cycle + divided - 1));
    EXPECT_EQ(rec.wake().max_us(), 0);  // the simulated schedule wakes exactly on time

    fw::TimingMeta m;
    m.clock = "simulated (back to back)";
    m.load = "none";
    m.camera = "sim";
    m.robot = "sim";
    fw::read_cpu_info(m.cpu_model, m.cpus);
    EXPECT_GT(m.cpus, 0);
    char buf[8192] = {};
    std::FILE* f = fmemopen(buf, sizeof buf, "w");
    rec.print_table(f, m);
    std::fclose(f);
    const std::string table = buf;
    for (const char* s : {"P99.9", "capture", "classify", "ONBOARD", "LOOP", "WAKE", "deadline misses 0", "(*)"})
        EXPECT_NE(table.find(s), std::string::npos) << s << "\n" << table;

    const std::string path = testing::TempDir() + "timing.json";
    ASSERT_TRUE(rec.write_json(path.c_str(), m, err)) << err;
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string json = ss.str();
    for (const char* s : {"\"format\": \"soccer-timing-report 1\"", "\"name\": \"segment\"", "\"p999_us\": 7",
                          "\"onboard\": false", "\"histogram\": [[7, 8, 170]]", "\"deadline_misses\": 0"})
        EXPECT_NE(json.find(s), std::string::npos) << s << "\n" << json.substr(0, 800);
    EXPECT_FALSE(rec.write_json("/nonexistent/dir/t.json", m, err));
    EXPECT_NE(err.find("/nonexistent/dir/t.json"), std::string::npos) << err;
}

}  // namespace
