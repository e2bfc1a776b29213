// learners: the thesis's Table 4.2 for any dataset: SVM, MLP, C4.5, naive Bayes and
// ConjunctiveRule on the same Weka folds, as mean +- std of the fold accuracies and Weka's overall
// percentage.   learners -t FILE [-x 10] [-s 1] [-c INDEX] [--only NAME] [--no-progress]
#include <cstdio>
#include <cstring>
#include <string>

#include "tools/learn/dataset.hpp"
#include "tools/learn/evaluation.hpp"
#include "tools/learn/learners.hpp"
#include "tools/learn/options.hpp"
#include "tools/learn/progress.hpp"

namespace {
int usage(const char* msg) {
    if (msg) std::fprintf(stderr, "learners: %s\n", msg);
    std::fprintf(stderr, "usage: learners -t FILE [-x 10] [-s 1] [-c INDEX] [--only NAME] [--no-progress]\n"
                         "  FILE: ARFF or CSV; NAME: a row of the table, e.g. 'C4.5'\n");
    return 2;
}
}  // namespace

int main(int argc, char** argv) {
    std::string file, cls, only;
    long folds = 10, seed = 1;
    bool progress = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--no-progress") { progress = false; continue; }
        if (i + 1 >= argc) return usage(("option " + a + " needs a value (or is unknown)").c_str());
        const char* v = argv[++i];
        if (a == "-t") file = v;
        else if (a == "-c") cls = v;
        else if (a == "--only") only = v;
        else if (a == "-x") { if (!learn::parse_int_arg(v, folds) || folds < 2 || folds > 1000) return usage("-x needs a whole number >= 2"); }
        else if (a == "-s") { if (!learn::parse_int_arg(v, seed)) return usage("-s needs a whole number"); }
        else return usage(("unknown option " + a).c_str());
    }
    if (file.empty()) return usage("no data file (-t FILE)");
    learn::Dataset d;
    std::string err;
    if (!learn::read_dataset(file, cls, d, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    if (static_cast<long>(d.rows()) < folds) {
        std::fprintf(stderr, "%s:0: %zu instances, fewer than the %ld folds\n", file.c_str(), d.rows(), folds);
        return 2;
    }
    std::printf("%s: %zu instances, %d attributes, class '%s'; %ld-fold cross-validation, seed %ld\n\n", file.c_str(),
                d.rows(), d.attribute_count() - 1, d.class_attribute().name.c_str(), folds, seed);
    std::printf("%-28s %-24s %s\n", "Machine learning algorithm", "% correct, mean +- std", "% correct overall (Weka)");
    for (const learn::LearnerEntry& e : learn::table42_learners()) {
        if (!only.empty() && only != e.name) continue;
        learn::Progress bar(std::string("learners: ") + e.name, static_cast<int>(folds), progress);
        const learn::CrossValidation cv = learn::cross_validate(
            [&] { return e.make(); }, d, learn::all_rows(d), static_cast<int>(folds), seed,
            [&](int done, int) { bar.update(done); });
        char ms[64];
        std::snprintf(ms, sizeof ms, "%.2f +- %.2f %%", cv.mean_pct(), cv.std_pct());
        std::printf("%-28s %-24s %.2f %%\n", e.name, ms, cv.eval.pct_correct());
        std::fflush(stdout);
    }
    return 0;
}
