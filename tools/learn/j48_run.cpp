// See j48_run.hpp.
#include "tools/learn/j48_run.hpp"

#include <chrono>
#include <cstdio>

#include "tools/learn/progress.hpp"
#include "tools/learn/text.hpp"

namespace learn {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

J48Run run_j48(const Dataset& d, const J48RunOptions& o) {
    J48Run r{J48(o.tree), nullptr, nullptr, 0, 0};
    const std::vector<int> rows = all_rows(d);
    auto t0 = std::chrono::steady_clock::now();
    r.model.train(d, rows);
    r.build_seconds = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    r.training = std::make_unique<Evaluation>(d);
    r.training->evaluate(r.model, d, rows);
    r.test_seconds = seconds_since(t0);
    if (o.cross_validate) {
        Progress bar("j48: cross-validation", o.folds, o.progress);
        r.cv = std::make_unique<CrossValidation>(cross_validate(
            [&] { return std::make_unique<J48>(o.tree); }, d, rows, o.folds, o.seed,
            [&](int done, int) { bar.update(done); }));
    }
    return r;
}

std::string weka_report(const J48Run& r, const J48RunOptions& o) {
    std::string s = o.typed_options.empty() ? "" : "\nOptions: " + o.typed_options + "\n";
    s += "\n" + r.model.text() + "\n";
    s += "\nTime taken to build model: " + weka_double(r.build_seconds, 2) + " seconds";
    s += "\nTime taken to test model on training data: " + weka_double(r.test_seconds, 2) + " seconds";
    s += r.training->summary("\n\n=== Error on training data ===\n");
    s += "\n\n" + r.training->matrix();
    if (r.cv) {
        s += "\n\n\n" + r.cv->eval.summary("=== Stratified cross-validation ===\n");
        s += "\n\n" + r.cv->eval.matrix() + "\n";
        char b[160];
        std::snprintf(b, sizeof b, "=== Accuracy across the %d folds (mean +- std) ===\n\n%.2f +- %.2f %%\n",
                      static_cast<int>(r.cv->fold_pct.size()), r.cv->mean_pct(), r.cv->std_pct());
        s += b;
    }
    return s;
}

std::string j48_model_file(const J48& m, const std::string& provenance) {
    std::string s = provenance;
    if (!s.empty() && s.back() != '\n') s += '\n';
    if (!s.empty()) s += '\n';
    return s + m.text();
}

}  // namespace learn
