// The flight recorder's cost in the loop: the whole firmware in the simulated field, cycles run
// in alternating rounds with the recorder off and on (same process, same field, same moment), each
// cycle's stage times read from the executive's trace on the real clock.
//   bench: recorder.cycle_us      the telemetry stage with the recorder on (record made, appended,
//                                 drained to disk; a frame every 17 cycles), mean per cycle
//   bench: recorder.loop_off_us / recorder.loop_on_us   the loop's work per cycle, off and on
//   bench: recorder.share_of_loop_pct                   cycle_us over the loop's work (goal < 2 %)
//   bench: recorder.frame_every_cycle_us                the same with a frame every cycle
//   bench: recorder.no_frames_cycle_us                  ...and with no frames (frame_every 0)
// Each figure is the median over pairs of rounds of the round's mean (less its top 1 %:
// preemptions); the ratio and the share are taken within each pair. Google Benchmark is not used: the
// unit of work is a firmware cycle, whose parts the executive times itself.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "tests/recorder/log_test_util.hpp"

namespace {

struct Round {
    double telemetry_us = 0;  // mean of the telemetry stage
    double work_us = 0;       // mean of the loop's work (every stage)
};

struct Rig {
    fw::HalSet hal_set;
    fw::Firmware firmware;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? 0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// The mean without the top 1 %: a shared machine preempts the process now and then, and one
// preemption inside a stage adds milliseconds that are the machine's, not the code's. The
// frame cycles (1 in 17, 6 %) stay in.
double trimmed_mean(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t keep = v.size() - v.size() / 100;
    double s = 0;
    for (std::size_t i = 0; i < keep; ++i) s += v[i];
    return keep ? s / static_cast<double>(keep) : 0;
}

// Runs `cycles` cycles of a firmware built from cfg, after 20 warm-up cycles.
bool run_round(Rig& rig, const fw::Config& cfg, int cycles, Round& out) {
    hal::SimClock clock;
    hal::MonotonicClock meter;
    std::string err;
    if (!rig.hal_set.init(cfg, clock.now_us(), err) ||
        !rig.firmware.init(cfg, clock, meter, rig.hal_set.camera(), rig.hal_set.base(), err)) {
        std::fprintf(stderr, "bench_recorder: %s\n", err.c_str());
        return false;
    }
    rig.firmware.run(20, nullptr);
    const std::size_t tel = fw::kCycleStages - 1;
    std::vector<double> tel_v, work_v;
    for (int i = 0; i < cycles; ++i) {
        rig.firmware.run_cycle();
        const fw::CycleTrace& t = rig.firmware.executive().trace();
        double work = 0;
        for (std::size_t s = 0; s < fw::kCycleStages; ++s)
            if ((t.ran >> s) & 1u) work += static_cast<double>(t.stage_us[s]);
        tel_v.push_back(static_cast<double>(t.stage_us[tel]));
        work_v.push_back(work);
    }
    if (cfg.recorder.enabled && rig.firmware.recorder().counts().dropped_records != 0)
        std::fprintf(stderr, "bench_recorder: %llu records dropped\n",
                     static_cast<unsigned long long>(rig.firmware.recorder().counts().dropped_records));
    rig.firmware.stop();
    out.telemetry_us = trimmed_mean(tel_v);
    out.work_us = trimmed_mean(work_v);
    return true;
}

}  // namespace

int main() {
    static Rig rig;
    logtest::ScratchDir dir;
    fw::Config off;
    off.behaviors.avoid_model = "models/avoid-sim.j48";
    fw::Config on = off;
    on.recorder.enabled = true;
    on.recorder.dir = dir.path() + "/log";
    fw::Config every = on;
    every.recorder.frame_every = 1;
    fw::Config noframes = on;
    noframes.recorder.frame_every = 0;

    // Short rounds, off and on back to back: the machine's load changes over seconds, so a pair
    // sees the same machine; the ratio is taken per pair, then the median over the pairs.
    constexpr int kRounds = 31, kCycles = 170;  // 170 = 10 frames at frame_every 17
    std::vector<double> tel_off, tel_on, tel_every, tel_noframes, work_off, work_on, ratio, share;
    for (int r = 0; r < kRounds; ++r) {
        Round a, b, c, d;
        // Alternate which goes first, so neither always runs on a cache the other warmed.
        const bool on_first = r % 2;
        if ((on_first && !run_round(rig, on, kCycles, b)) || !run_round(rig, off, kCycles, a) ||
            (!on_first && !run_round(rig, on, kCycles, b)))
            return 2;
        if (r % 3 == 0) {  // the variants, on a third of the rounds
            if (!run_round(rig, every, kCycles, c) || !run_round(rig, noframes, kCycles, d)) return 2;
            tel_every.push_back(c.telemetry_us);
            tel_noframes.push_back(d.telemetry_us);
        }
        tel_off.push_back(a.telemetry_us);
        work_off.push_back(a.work_us);
        tel_on.push_back(b.telemetry_us);
        work_on.push_back(b.work_us);
        ratio.push_back(b.work_us / a.work_us);
        share.push_back(100.0 * (b.telemetry_us - a.telemetry_us) / a.work_us);
        // The logs are not kept: rounds would fill the disk's cache with them.
        for (const std::string& f : logtest::ScratchDir::list(on.recorder.dir)) std::remove(f.c_str());
    }
    std::printf("recorder bench: %d pairs of rounds (%d cycles) off / on, medians over the pairs\n", kRounds, kCycles);
    std::printf("bench: recorder.telemetry_off_us %.2f us\n", median(tel_off));
    std::printf("bench: recorder.cycle_us %.2f us\n", median(tel_on));
    std::printf("bench: recorder.frame_every_cycle_us %.2f us\n", median(tel_every));
    std::printf("bench: recorder.no_frames_cycle_us %.2f us\n", median(tel_noframes));
    std::printf("bench: recorder.loop_off_us %.1f us\n", median(work_off));
    std::printf("bench: recorder.loop_on_us %.1f us\n", median(work_on));
    std::printf("bench: recorder.loop_on_over_off %.3f x\n", median(ratio));
    std::printf("bench: recorder.share_of_loop_pct %.2f %%\n", median(share));
    rmdir(on.recorder.dir.c_str());
    return 0;
}
