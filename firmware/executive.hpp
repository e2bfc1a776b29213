// The cyclic executive: one single-threaded loop on absolute deadlines running a const stage table,
// with per-stage budgets, overrun / shed / fault counts, histograms, and a safe state on any fault.
#pragma once
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "hal/clock.hpp"

namespace fw {

using hal::Micros;

enum class StageResult : std::uint8_t { ok, fault };

// One row of the cycle table. Ctx is the executive-owned blackboard the stages read and write.
template <class Ctx>
struct Stage {
    const char* name;
    StageResult (*fn)(Ctx&);
    std::uint32_t budget_us;
    std::uint16_t rate_divider;  // runs on cycles where cycle % rate_divider == 0
    bool required;               // a required stage's fault puts the robot in the safe state
    const char* inputs;          // documentation, printed with --stats
    const char* outputs;
    bool after_fault = false;    // still runs after a required stage's fault ended the cycle's work
};

// Fixed log2 histogram of durations: bucket 0 holds 0 us, bucket k holds [2^(k-1), 2^k) us, the
// last bucket everything from 2^(kBuckets-2) us up (about 1 s); nothing is allocated.
struct Histogram {
    static constexpr int kBuckets = 22;
    std::uint32_t counts[kBuckets] = {};

    static int bucket_of(Micros us);
    static Micros upper_bound_us(int bucket);  // exclusive upper edge of a bucket
    void add(Micros us) { ++counts[bucket_of(us)]; }
    // Upper edge of the bucket holding quantile q (0..1): "q of samples took less than this".
    Micros quantile_upper_us(double q) const;
    std::uint64_t total() const;
};

struct DurationStats {
    std::uint64_t n = 0;
    Micros min_us = 0, max_us = 0, sum_us = 0;
    Histogram hist;

    void add(Micros us);
    double mean_us() const { return n ? static_cast<double>(sum_us) / static_cast<double>(n) : 0.0; }
};

struct StageStats {
    DurationStats time;
    std::uint64_t overruns = 0;  // ran longer than the budget
    std::uint64_t shed = 0;      // optional stage not started: its budget did not fit the time left
    std::uint64_t faults = 0;    // returned StageResult::fault
    std::uint64_t skipped = 0;   // not run because a required stage earlier in the cycle failed
};

struct LoopStats {
    std::uint64_t cycles = 0;
    std::uint64_t deadline_misses = 0;  // cycles whose work ended past the next deadline
    std::uint64_t slips = 0;            // whole periods skipped after such overruns
    std::uint64_t safe_states = 0;      // times the safe state was commanded
    DurationStats compute;              // sum of the cycle's work, on the measuring clock
    DurationStats latency;              // wake-up time minus deadline, on the schedule clock
};

constexpr std::size_t kMaxStages = 8;

// The cycle under way (or the last one run), for the stages that report on it (telemetry):
// its number, deadline and wake-up time, and per stage whether it ran, faulted and for how long.
struct CycleTrace {
    std::uint64_t cycle = 0;
    Micros deadline_us = 0;
    Micros wake_us = 0;
    std::uint32_t ran = 0;      // bit i: stage i ran (the running stage's bit is set after it)
    std::uint32_t faulted = 0;  // bit i: stage i returned a fault
    std::size_t running = 0;    // the stage now running
    Micros stage_us[kMaxStages] = {};  // the newest duration of each stage (kept when it did not run)
};

// Core bookkeeping shared by every Executive<Ctx>: schedule arithmetic and stats.
class ExecutiveCore {
public:
    static constexpr std::uint32_t kCanary = 0xC0FFEE42u;

    ExecutiveCore(Micros period_us, hal::Clock& schedule, hal::Clock& meter)
        : period_us_(period_us), schedule_(schedule), meter_(meter) {}

    Micros period_us() const { return period_us_; }
    const LoopStats& loop_stats() const { return loop_; }
    const StageStats& stage_stats(std::size_t i) const { return stages_[i]; }
    Micros next_deadline_us() const { return deadline_us_; }
    bool canary_intact() const { return canary_ == kCanary; }
    const CycleTrace& trace() const { return trace_; }

    // After a cycle's work ended at end_us: count a miss and slips, and move the deadline on by
    // whole periods so the phase never drifts.
    void advance_deadline(Micros end_us);

protected:
    Micros period_us_;
    hal::Clock& schedule_;  // decides when cycles start (simulated or real)
    hal::Clock& meter_;     // measures stage durations (the same clock, or real CPU time in sim)
    Micros deadline_us_ = 0;
    bool started_ = false;
    LoopStats loop_;
    StageStats stages_[kMaxStages];
    CycleTrace trace_;
    std::uint32_t canary_ = kCanary;  // right after the fixed array: an overrun write shows here
};

template <class Ctx>
class Executive : public ExecutiveCore {
public:
    using SafeStateFn = void (*)(Ctx&);

    // table must outlive the executive; count <= kMaxStages (checked by the caller: see valid()).
    Executive(const Stage<Ctx>* table, std::size_t count, Micros period_us, hal::Clock& schedule,
              hal::Clock& meter, SafeStateFn safe_state)
        : ExecutiveCore(period_us, schedule, meter),
          table_(table),
          count_(count <= kMaxStages ? count : 0),
          safe_state_(safe_state) {}

    bool valid() const { return count_ > 0 && period_us_ > 0; }
    std::size_t stage_count() const { return count_; }
    const Stage<Ctx>& stage(std::size_t i) const { return table_[i]; }

    // Sleeps to the next deadline and runs one cycle.
    void run_cycle(Ctx& ctx);

    // Runs cycles until `cycles` have run (0 = no limit) or *stop becomes non-zero.
    void run(Ctx& ctx, std::uint64_t cycles, const volatile std::sig_atomic_t* stop) {
        for (std::uint64_t i = 0; cycles == 0 || i < cycles; ++i) {
            if (stop && *stop) break;
            run_cycle(ctx);
        }
    }

    void enter_safe_state(Ctx& ctx) {
        ++loop_.safe_states;
        if (safe_state_) safe_state_(ctx);
    }

private:
    const Stage<Ctx>* table_;
    std::size_t count_;
    SafeStateFn safe_state_;
};

template <class Ctx>
void Executive<Ctx>::run_cycle(Ctx& ctx) {
    if (!started_) {
        deadline_us_ = schedule_.now_us();
        started_ = true;
    }
    schedule_.sleep_until_us(deadline_us_);
    const Micros wake_us = schedule_.now_us();
    loop_.latency.add(wake_us - deadline_us_);
    const Micros end_of_period_us = deadline_us_ + period_us_;
    const std::uint64_t cycle = loop_.cycles++;
    trace_.cycle = cycle;
    trace_.deadline_us = deadline_us_;
    trace_.wake_us = wake_us;
    trace_.ran = trace_.faulted = 0;

    Micros work_us = 0;
    bool aborted = false;
    for (std::size_t i = 0; i < count_; ++i) {
        const Stage<Ctx>& s = table_[i];
        StageStats& st = stages_[i];
        if (s.rate_divider > 1 && cycle % s.rate_divider != 0) continue;
        if (aborted && !s.after_fault) {
            ++st.skipped;
            continue;
        }
        if (!s.required && static_cast<Micros>(s.budget_us) > end_of_period_us - schedule_.now_us()) {
            ++st.shed;
            continue;
        }
        trace_.running = i;
        const Micros t0 = meter_.now_us();
        const StageResult r = s.fn(ctx);
        const Micros dt = meter_.now_us() - t0;
        trace_.stage_us[i] = dt;
        trace_.ran |= 1u << i;
        if (r == StageResult::fault) trace_.faulted |= 1u << i;
        work_us += dt;
        st.time.add(dt);
        if (dt > static_cast<Micros>(s.budget_us)) ++st.overruns;
        if (r == StageResult::fault) {
            ++st.faults;
            if (s.required) {
                enter_safe_state(ctx);
                aborted = true;
            }
        }
    }
    loop_.compute.add(work_us);
    advance_deadline(schedule_.now_us());
}

// Writes the fixed-format stats table (one line per stage, then the loop) to out.
template <class Ctx>
void print_stats(const Executive<Ctx>& ex, std::FILE* out);
void print_stage_line(std::FILE* out, const char* name, std::uint32_t budget_us, const StageStats& s);
void print_loop_lines(std::FILE* out, const ExecutiveCore& ex);

template <class Ctx>
void print_stats(const Executive<Ctx>& ex, std::FILE* out) {
    std::fprintf(out, "%-10s %7s %8s %7s %7s %8s %7s %6s %6s %6s %6s\n", "STAGE", "BUDGET", "RUNS",
                 "MIN", "MAX", "AVG", "P99<", "OVR", "SHED", "FAIL", "SKIP");
    for (std::size_t i = 0; i < ex.stage_count(); ++i)
        print_stage_line(out, ex.stage(i).name, ex.stage(i).budget_us, ex.stage_stats(i));
    print_loop_lines(out, ex);
}

}  // namespace fw
