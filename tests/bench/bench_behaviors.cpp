// Cost of the arbitrate stage: one Controller::step (memory, avoid tree, wiring) and one avoid
// tree classification, for the cycle table's budget. No peer library does this, so no ratio.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "behaviors/subsumption.hpp"

namespace {

behaviors::J48Tree g_tree;

std::vector<vision::Percept> percepts() {
    std::vector<vision::Percept> v;
    for (int k = 0; k < 64; ++k) {
        vision::Percept p;
        if (k % 4 == 1) { p.ball.seen = true; p.ball.bearing_deg = static_cast<float>(k % 30 - 15); p.ball.distance_cm = 80; }
        if (k % 4 == 2) {
            p.ball.seen = true; p.ball.area_px = 1444; p.ball.cx = 39.5f; p.ball.y0 = 30; p.ball.y1 = 59;
            p.goal.seen = true; p.goal.bearing_deg = static_cast<float>(k % 20 - 10); p.goal.distance_cm = 90;
        }
        p.line_seen = true;  // the tree runs every cycle, mostly "no collision"
        p.line_features.sr_row2 = k % 16 == 0 ? 50.0f : 20.0f;
        p.line_features.mean_length = 20;
        p.line_features.cont_length = static_cast<float>(100 + k);
        v.push_back(p);
    }
    return v;
}

void BM_ControllerStep(benchmark::State& st) {
    behaviors::Controller c;
    std::string err;
    if (!c.init(behaviors::BehaviorConfig{}, g_tree, err)) st.SkipWithError(err.c_str());
    const std::vector<vision::Percept> ps = percepts();
    std::int64_t now = 0;
    std::size_t i = 0;
    for (auto _ : st) {
        benchmark::DoNotOptimize(c.step(ps[i], now));
        now += 58824;
        i = (i + 1) % ps.size();
    }
}
BENCHMARK(BM_ControllerStep);

void BM_TreeClassify(benchmark::State& st) {
    const std::vector<vision::Percept> ps = percepts();
    std::vector<std::array<double, behaviors::kLineAttributeCount>> xs(ps.size());
    for (std::size_t k = 0; k < ps.size(); ++k) {
        double x[behaviors::kLineAttributeCount];
        behaviors::line_feature_values(ps[k].line_features, x);
        for (int a = 0; a < behaviors::kLineAttributeCount; ++a) xs[k][a] = x[a];
    }
    std::size_t i = 0;
    for (auto _ : st) {
        benchmark::DoNotOptimize(g_tree.classify(xs[i].data()));
        i = (i + 1) % xs.size();
    }
}
BENCHMARK(BM_TreeClassify);

// Prints the medians of the repetitions as `bench:` lines.
class Reporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs)
            if (r.aggregate_name == "median") medians.push_back({r.run_name.function_name, r.GetAdjustedRealTime()});
    }
    std::vector<std::pair<std::string, double>> medians;
};

}  // namespace

int main(int argc, char** argv) {
    std::string err;
    if (!g_tree.load("models/avoid-thesis.j48", behaviors::line_feature_schema(), err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    std::vector<char*> args(argv, argv + argc);
    std::string reps = "--benchmark_repetitions=5";
    args.push_back(reps.data());
    int n = static_cast<int>(args.size());
    benchmark::Initialize(&n, args.data());
    Reporter rep;
    benchmark::RunSpecifiedBenchmarks(&rep);
    std::printf("\n");  // the console reporter leaves a colour-reset code at the line start
    for (const auto& m : rep.medians) {
        const char* name = m.first == "BM_ControllerStep" ? "behaviors.step_ns" : "behaviors.tree_classify_ns";
        std::printf("bench: %s %.1f ns\n", name, m.second);
    }
    return 0;
}
