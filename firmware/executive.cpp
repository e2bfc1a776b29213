// Schedule arithmetic, duration statistics and the fixed-format stats table of the executive.
#include "firmware/executive.hpp"

namespace fw {

int Histogram::bucket_of(Micros us) {
    if (us <= 0) return 0;
    int b = 1;
    std::uint64_t edge = 2;  // bucket b holds [edge/2, edge)
    while (b < kBuckets - 1 && static_cast<std::uint64_t>(us) >= edge) {
        edge <<= 1;
        ++b;
    }
    return b;
}

Micros Histogram::upper_bound_us(int bucket) {
    if (bucket <= 0) return 1;
    return static_cast<Micros>(1) << bucket;
}

std::uint64_t Histogram::total() const {
    std::uint64_t n = 0;
    for (std::uint32_t c : counts) n += c;
    return n;
}

Micros Histogram::quantile_upper_us(double q) const {
    const std::uint64_t n = total();
    if (n == 0) return 0;
    const double want = q * static_cast<double>(n);
    std::uint64_t seen = 0;
    for (int b = 0; b < kBuckets; ++b) {
        seen += counts[b];
        if (static_cast<double>(seen) >= want) return upper_bound_us(b);
    }
    return upper_bound_us(kBuckets - 1);
}

void DurationStats::add(Micros us) {
    if (n == 0 || us < min_us) min_us = us;
    if (n == 0 || us > max_us) max_us = us;
    sum_us += us;
    ++n;
    hist.add(us);
}

void ExecutiveCore::advance_deadline(Micros end_us) {
    const Micros next = deadline_us_ + period_us_;
    if (end_us <= next) {
        deadline_us_ = next;
        return;
    }
    // The work ran into later periods: skip every period whose start has already passed.
    const Micros late = end_us - deadline_us_;
    const Micros periods = (late + period_us_ - 1) / period_us_;  // >= 2
    ++loop_.deadline_misses;
    loop_.slips += static_cast<std::uint64_t>(periods - 1);
    deadline_us_ += periods * period_us_;
}

void print_stage_line(std::FILE* out, const char* name, std::uint32_t budget_us, const StageStats& s) {
    std::fprintf(out, "%-10s %7u %8llu %7lld %7lld %8.1f %7lld %6llu %6llu %6llu %6llu\n", name,
                 budget_us, static_cast<unsigned long long>(s.time.n),
                 static_cast<long long>(s.time.min_us), static_cast<long long>(s.time.max_us),
                 s.time.mean_us(), static_cast<long long>(s.time.hist.quantile_upper_us(0.99)),
                 static_cast<unsigned long long>(s.overruns), static_cast<unsigned long long>(s.shed),
                 static_cast<unsigned long long>(s.faults), static_cast<unsigned long long>(s.skipped));
}

void print_loop_lines(std::FILE* out, const ExecutiveCore& ex) {
    const LoopStats& l = ex.loop_stats();
    std::fprintf(out, "%-10s %7lld %8llu %7lld %7lld %8.1f %7lld   (work per cycle)\n", "LOOP",
                 static_cast<long long>(ex.period_us()), static_cast<unsigned long long>(l.cycles),
                 static_cast<long long>(l.compute.min_us), static_cast<long long>(l.compute.max_us),
                 l.compute.mean_us(), static_cast<long long>(l.compute.hist.quantile_upper_us(0.99)));
    std::fprintf(out, "%-10s %7s %8llu %7lld %7lld %8.1f %7lld   (wake-up latency)\n", "WAKE", "-",
                 static_cast<unsigned long long>(l.latency.n), static_cast<long long>(l.latency.min_us),
                 static_cast<long long>(l.latency.max_us), l.latency.mean_us(),
                 static_cast<long long>(l.latency.hist.quantile_upper_us(0.99)));
    std::fprintf(out, "deadline misses %llu, slips %llu, safe states %llu\n",
                 static_cast<unsigned long long>(l.deadline_misses),
                 static_cast<unsigned long long>(l.slips), static_cast<unsigned long long>(l.safe_states));
}

}  // namespace fw
