// Fine histograms, the per-cycle sampler and the report's table and JSON.
#include "firmware/timing_report.hpp"

#include <unistd.h>

#include <cstring>
#include <fstream>

namespace fw {

namespace {
struct Band {
    Micros start, width;
    int first;  // index of its first bucket
};
constexpr Band kBands[] = {{0, 1, 0}, {2000, 10, 2000}, {20000, 100, 3800}, {200000, 1000, 5600}};
constexpr Micros kTop = 2000000;  // from here the overflow bucket
}  // namespace

int FineHistogram::bucket_of(Micros us) {
    if (us < 0) return 0;
    if (us >= kTop) return kBuckets - 1;
    for (int i = 3; i >= 0; --i)
        if (us >= kBands[i].start) return kBands[i].first + static_cast<int>((us - kBands[i].start) / kBands[i].width);
    return 0;
}

Micros FineHistogram::lower_us(int b) {
    if (b >= kBuckets - 1) return kTop;
    for (int i = 3; i >= 0; --i)
        if (b >= kBands[i].first) return kBands[i].start + (b - kBands[i].first) * kBands[i].width;
    return 0;
}

Micros FineHistogram::upper_us(int b) {
    if (b >= kBuckets - 1) return static_cast<Micros>(1) << 62;
    return lower_us(b + 1);
}

void FineHistogram::add(Micros us) {
    if (us < 0) ++negative_;
    if (n_ == 0 || us < min_) min_ = us;
    if (n_ == 0 || us > max_) max_ = us;
    sum_ += us;
    ++n_;
    ++counts_[bucket_of(us)];
}

Micros FineHistogram::quantile_us(double q) const {
    if (n_ == 0) return 0;
    const double want = q * static_cast<double>(n_);
    std::uint64_t seen = 0;
    for (int b = 0; b < kBuckets; ++b) {
        seen += counts_[b];
        if (counts_[b] && static_cast<double>(seen) >= want) {
            const Micros last = upper_us(b) - 1;
            return last < max_ ? (last > min_ ? last : min_) : max_;
        }
    }
    return max_;
}

bool TimingRecorder::is_onboard_stage(const char* name) { return std::strcmp(name, "capture") != 0; }

void TimingRecorder::attach(const Executive<Blackboard>& ex) {
    ex_ = &ex;
    for (std::size_t i = 0; i < ex.stage_count() && i < kMax; ++i) {
        last_n_[i] = ex.stage_stats(i).time.n;
        last_sum_[i] = ex.stage_stats(i).time.sum_us;
    }
    last_loop_n_ = ex.loop_stats().compute.n;
    last_loop_sum_ = ex.loop_stats().compute.sum_us;
    last_wake_n_ = ex.loop_stats().latency.n;
    last_wake_sum_ = ex.loop_stats().latency.sum_us;
}

void TimingRecorder::sample() {
    if (!ex_) return;
    const LoopStats& l = ex_->loop_stats();
    if (l.compute.n == last_loop_n_) return;  // no cycle since the last sample
    Micros capture_us = 0;
    for (std::size_t i = 0; i < ex_->stage_count() && i < kMax; ++i) {
        const DurationStats& t = ex_->stage_stats(i).time;
        if (t.n != last_n_[i]) {
            const Micros dt = t.sum_us - last_sum_[i];
            stage_[i].add(dt);
            if (!is_onboard_stage(ex_->stage(i).name)) capture_us += dt;
        }
        last_n_[i] = t.n;
        last_sum_[i] = t.sum_us;
    }
    const Micros work = l.compute.sum_us - last_loop_sum_;
    loop_.add(work);
    onboard_.add(work - capture_us);
    if (l.latency.n != last_wake_n_) wake_.add(l.latency.sum_us - last_wake_sum_);
    last_loop_n_ = l.compute.n;
    last_loop_sum_ = l.compute.sum_us;
    last_wake_n_ = l.latency.n;
    last_wake_sum_ = l.latency.sum_us;
    ++cycles_;
}

namespace {

void table_line(std::FILE* out, const char* name, const char* budget, const FineHistogram& h, const char* extra) {
    std::fprintf(out, "%-11s %7s %8llu %7lld %7lld %7lld %7lld %8lld %8.1f  %s\n", name, budget,
                 static_cast<unsigned long long>(h.total()), static_cast<long long>(h.min_us()),
                 static_cast<long long>(h.quantile_us(0.5)), static_cast<long long>(h.quantile_us(0.99)),
                 static_cast<long long>(h.quantile_us(0.999)), static_cast<long long>(h.max_us()), h.mean_us(), extra);
}

void json_string(std::ostream& o, const std::string& s) {
    o << '"';
    for (char c : s) {
        if (c == '"' || c == '\\')
            o << '\\' << c;
        else if (static_cast<unsigned char>(c) < 0x20)
            o << ' ';
        else
            o << c;
    }
    o << '"';
}

void json_hist(std::ostream& o, const FineHistogram& h) {
    o << "\"n\": " << h.total() << ", \"min_us\": " << h.min_us() << ", \"p50_us\": " << h.quantile_us(0.5)
      << ", \"p99_us\": " << h.quantile_us(0.99) << ", \"p999_us\": " << h.quantile_us(0.999)
      << ", \"max_us\": " << h.max_us() << ", \"mean_us\": " << h.mean_us() << ", \"negative\": " << h.negative()
      << ", \"histogram\": [";
    bool first = true;
    for (int b = 0; b < FineHistogram::kBuckets; ++b) {
        if (!h.count(b)) continue;
        o << (first ? "" : ", ") << '[' << FineHistogram::lower_us(b) << ", "
          << (b == FineHistogram::kBuckets - 1 ? -1 : FineHistogram::upper_us(b)) << ", " << h.count(b) << ']';
        first = false;
    }
    o << ']';
}

}  // namespace

void TimingRecorder::print_table(std::FILE* out, const TimingMeta& m) const {
    if (!ex_) return;
    const LoopStats& l = ex_->loop_stats();
    std::fprintf(out, "timing report: %llu cycles, clock %s, period %lld us, load %s%s%s\n",
                 static_cast<unsigned long long>(cycles_), m.clock.c_str(), static_cast<long long>(ex_->period_us()),
                 m.load.c_str(), m.load_command.empty() ? "" : " (", m.load_command.empty() ? "" : (m.load_command + ")").c_str());
    std::fprintf(out, "  CPU %s, %d CPUs; %s; camera %s, robot %s; %.1f s wall\n", m.cpu_model.c_str(), m.cpus,
                 m.rt.c_str(), m.camera.c_str(), m.robot.c_str(), m.wall_s);
    std::fprintf(out, "%-11s %7s %8s %7s %7s %7s %7s %8s %8s  %s\n", "STAGE", "BUDGET", "RUNS", "MIN", "P50", "P99",
                 "P99.9", "MAX", "MEAN", "OVERRUNS (all in us)");
    char budget[24], extra[64];
    for (std::size_t i = 0; i < ex_->stage_count() && i < kMax; ++i) {
        std::snprintf(budget, sizeof budget, "%u", ex_->stage(i).budget_us);
        std::snprintf(extra, sizeof extra, "%llu%s", static_cast<unsigned long long>(ex_->stage_stats(i).overruns),
                      is_onboard_stage(ex_->stage(i).name) ? "" : "  (*)");
        table_line(out, ex_->stage(i).name, budget, stage_[i], extra);
    }
    Micros onboard_budget = 0;
    for (std::size_t i = 0; i < ex_->stage_count(); ++i)
        if (is_onboard_stage(ex_->stage(i).name)) onboard_budget += ex_->stage(i).budget_us;
    std::snprintf(budget, sizeof budget, "%lld", static_cast<long long>(onboard_budget));
    table_line(out, "ONBOARD", budget, onboard_, "per cycle, every stage but capture");
    std::snprintf(budget, sizeof budget, "%lld", static_cast<long long>(ex_->period_us()));
    table_line(out, "LOOP", budget, loop_, "work per cycle");
    table_line(out, "WAKE", "-", wake_, "wake-up latency (woken - deadline)");
    std::fprintf(out, "deadline misses %llu, slips %llu, safe states %llu\n",
                 static_cast<unsigned long long>(l.deadline_misses), static_cast<unsigned long long>(l.slips),
                 static_cast<unsigned long long>(l.safe_states));
    std::fprintf(out, "(*) capture here is the %s; on the robot it is the grabber's dequeue + convert\n",
                 m.camera == "v4l2" ? "V4L2 grabber" : "simulated world's cost (physics + ray-cast render)");
}

bool TimingRecorder::write_json(const char* path, const TimingMeta& m, std::string& error) const {
    std::ofstream o(path);
    if (!o) {
        error = std::string(path) + ": cannot write: " + std::strerror(errno);
        return false;
    }
    const LoopStats& l = ex_->loop_stats();
    o << "{\n  \"format\": \"soccer-timing-report 1\",\n  \"command\": ";
    json_string(o, m.command);
    o << ",\n  \"clock\": ";
    json_string(o, m.clock);
    o << ",\n  \"period_us\": " << ex_->period_us() << ",\n  \"cycles\": " << cycles_ << ",\n  \"wall_s\": " << m.wall_s
      << ",\n  \"load\": ";
    json_string(o, m.load);
    o << ",\n  \"load_command\": ";
    json_string(o, m.load_command);
    o << ",\n  \"cpu_model\": ";
    json_string(o, m.cpu_model);
    o << ",\n  \"cpus\": " << m.cpus << ",\n  \"rt\": ";
    json_string(o, m.rt);
    o << ",\n  \"camera\": ";
    json_string(o, m.camera);
    o << ",\n  \"robot\": ";
    json_string(o, m.robot);
    o << ",\n  \"deadline_misses\": " << l.deadline_misses << ",\n  \"slips\": " << l.slips
      << ",\n  \"safe_states\": " << l.safe_states << ",\n  \"stages\": [\n";
    for (std::size_t i = 0; i < ex_->stage_count() && i < kMax; ++i) {
        const StageStats& s = ex_->stage_stats(i);
        o << "    {\"name\": ";
        json_string(o, ex_->stage(i).name);
        o << ", \"budget_us\": " << ex_->stage(i).budget_us << ", \"onboard\": "
          << (is_onboard_stage(ex_->stage(i).name) ? "true" : "false") << ", \"overruns\": " << s.overruns
          << ", \"shed\": " << s.shed << ", \"faults\": " << s.faults << ", \"skipped\": " << s.skipped << ", ";
        json_hist(o, stage_[i]);
        o << (i + 1 < ex_->stage_count() ? "},\n" : "}\n");
    }
    o << "  ],\n  \"onboard\": {";
    json_hist(o, onboard_);
    o << "},\n  \"loop\": {";
    json_hist(o, loop_);
    o << "},\n  \"wake\": {";
    json_hist(o, wake_);
    o << "}\n}\n";
    o.flush();
    if (!o) {
        error = std::string(path) + ": write failed";
        return false;
    }
    return true;
}

void read_cpu_info(std::string& model, int& cpus) {
    cpus = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
    model = "unknown";
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        // x86: "model name : ..."; arm64 kernels often give only "CPU part", so keep the first
        // of either.
        if (line.rfind("model name", 0) == 0 || line.rfind("Model", 0) == 0) {
            const std::size_t c = line.find(':');
            if (c != std::string::npos) {
                model = line.substr(c + 1);
                while (!model.empty() && model[0] == ' ') model.erase(0, 1);
                return;
            }
        }
    }
}

}  // namespace fw
