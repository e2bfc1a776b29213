// What `j48 -t FILE` does, as a library call the tools and tests share: train J48 on the whole
// file, score it on the training data, cross-validate on Weka's folds, and print it all in the
// layout of Weka's `java weka.classifiers.trees.J48 -t FILE`.
#pragma once
#include <memory>
#include <string>

#include "tools/learn/c45.hpp"
#include "tools/learn/evaluation.hpp"

namespace learn {

struct J48RunOptions {
    J48Options tree;
    bool cross_validate = true;  // off with -no-cv
    int folds = 10;              // -x
    long seed = 1;               // -s
    bool progress = false;       // progress bar on stderr (when it is a terminal)
    // The learner's options as the user typed them; Weka echoes them as "Options: ..." (none typed:
    // no such line).
    std::string typed_options;
};

struct J48Run {
    J48 model;
    std::unique_ptr<Evaluation> training;
    std::unique_ptr<CrossValidation> cv;
    double build_seconds = 0, test_seconds = 0;
};

J48Run run_j48(const Dataset& d, const J48RunOptions& o);
// Weka's output: options, the tree, timings, training and cross-validation summaries and
// confusion matrices; then the per-fold accuracy as mean +- std (the thesis's form).
std::string weka_report(const J48Run& r, const J48RunOptions& o);
// The model file the firmware reads (behaviors/j48.hpp): provenance lines, then the tree exactly
// as Weka prints it.
std::string j48_model_file(const J48& m, const std::string& provenance);

}  // namespace learn
