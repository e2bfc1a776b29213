// The worst-case timing report: every cycle's stage durations, onboard work, whole-loop work and
// wake-up latency (cyclictest's method: woken time minus the absolute deadline) go into fixed
// fine histograms (1 us buckets to 2 ms, then 10 us to 20 ms, 100 us to 200 ms, 1 ms to 2 s, one
// overflow bucket), read back as min / p50 / p99 / p99.9 / max; with overruns, deadline misses and
// slips from the executive. Written as a text table and as JSON (tools/timing_plot draws the
// histograms). Fed by Firmware's cycle hook; it reads the executive's stats and keeps the
// difference since the last cycle, so the executive itself is unchanged. Nothing is allocated
// after attach().
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "firmware/cycle.hpp"
#include "firmware/executive.hpp"

namespace fw {

class FineHistogram {
public:
    // [0, 2000) by 1 us, [2000, 20000) by 10, [20000, 200000) by 100, [200000, 2000000) by 1000,
    // then one overflow bucket.
    static constexpr int kBuckets = 2000 + 1800 + 1800 + 1800 + 1;
    static int bucket_of(Micros us);
    static Micros lower_us(int b);
    static Micros upper_us(int b);  // exclusive; the overflow bucket's is 2^62

    void add(Micros us);
    std::uint64_t total() const { return n_; }
    Micros min_us() const { return min_; }
    Micros max_us() const { return max_; }
    double mean_us() const { return n_ ? static_cast<double>(sum_) / static_cast<double>(n_) : 0.0; }
    // The smallest value v with at least q of the samples <= v: exact in the 1 us range, the
    // bucket's last value beyond it (a conservative figure), never above max.
    Micros quantile_us(double q) const;
    std::uint32_t count(int b) const { return counts_[b]; }
    std::uint64_t negative() const { return negative_; }  // samples below 0 (counted in bucket 0)

private:
    std::uint32_t counts_[kBuckets] = {};
    std::uint64_t n_ = 0, negative_ = 0;
    Micros min_ = 0, max_ = 0, sum_ = 0;
};

// What the report says about the run besides the numbers.
struct TimingMeta {
    std::string clock;        // "simulated (back to back)" or "real"
    std::string load;         // "none", "cpu", "io", "mem"
    std::string load_command; // the stress-ng command line, empty without load
    std::string camera, robot;  // [camera] source, [robot] port
    std::string rt;           // describe(RtStatus)
    std::string cpu_model;    // /proc/cpuinfo "model name"
    int cpus = 0;             // online CPUs
    double wall_s = 0;        // real seconds the run took
    std::string command;      // the command line
};

class TimingRecorder {
public:
    static constexpr std::size_t kMax = kMaxStages;
    // Starts from the executive's current counts (call after Firmware::init, before running).
    void attach(const Executive<Blackboard>& ex);
    // After every cycle: the durations of the cycle that just ended.
    void sample();
    std::uint64_t cycles() const { return cycles_; }
    const FineHistogram& stage(std::size_t i) const { return stage_[i]; }
    const FineHistogram& onboard() const { return onboard_; }
    const FineHistogram& loop() const { return loop_; }
    const FineHistogram& wake() const { return wake_; }

    // Writes the table (to out) and the JSON file; false with a message when the file cannot be
    // written.
    void print_table(std::FILE* out, const TimingMeta& meta) const;
    bool write_json(const char* path, const TimingMeta& meta, std::string& error) const;

    // A stage whose cost here is the simulated world's rather than the onboard computer's.
    static bool is_onboard_stage(const char* name);

private:
    const Executive<Blackboard>* ex_ = nullptr;
    std::uint64_t last_n_[kMax] = {};
    Micros last_sum_[kMax] = {};
    std::uint64_t last_loop_n_ = 0, last_wake_n_ = 0;
    Micros last_loop_sum_ = 0, last_wake_sum_ = 0;
    std::uint64_t cycles_ = 0;
    FineHistogram stage_[kMax];
    FineHistogram onboard_, loop_, wake_;
};

// CPU model name and online CPUs of this machine (for the report's header).
void read_cpu_info(std::string& model, int& cpus);

}  // namespace fw
