// Weka's Evaluation for a nominal class: confusion matrix, kappa, the error measures against the
// training priors, and the summary and matrix text in Weka's layout; cross-validation on Weka's
// folds with per-fold accuracy (the thesis's mean +- std form).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tools/learn/classifier.hpp"
#include "tools/learn/folds.hpp"

namespace learn {

class Evaluation {
public:
    explicit Evaluation(const Dataset& d);
    // Evaluation.setPriors: Laplace-started class counts of the training rows.
    void set_priors(const Dataset& d, const std::vector<int>& train);
    // Scores c on the rows (evaluateModel); returns the weight classified correctly.
    double evaluate(const Classifier& c, const Dataset& d, const std::vector<int>& rows);
    void add(const std::vector<double>& dist, int actual, double weight);

    double correct() const { return correct_; }
    double incorrect() const { return incorrect_; }
    double total() const { return with_class_; }
    double pct_correct() const { return 100 * correct_ / with_class_; }
    double kappa() const;
    double mean_absolute_error() const;
    double root_mean_squared_error() const;
    double relative_absolute_error() const;
    double root_relative_squared_error() const;
    double confusion(int actual, int predicted) const { return matrix_[static_cast<std::size_t>(actual * nc_ + predicted)]; }

    // toSummaryString(title, false) and toMatrixString() as Weka prints them.
    std::string summary(const std::string& title) const;
    std::string matrix() const;

private:
    int nc_;
    std::vector<std::string> names_;
    std::vector<double> matrix_, priors_;
    double priors_sum_ = 0;
    double correct_ = 0, incorrect_ = 0, unclassified_ = 0, with_class_ = 0, missing_class_ = 0;
    double abs_err_ = 0, sqr_err_ = 0, prior_abs_err_ = 0, prior_sqr_err_ = 0;
};

struct CrossValidation {
    Evaluation eval;
    std::vector<double> fold_pct;  // accuracy of each fold, percent
    std::vector<double> fold_correct;
    double mean_pct() const;
    double std_pct() const;  // sample standard deviation across folds
};

// Called after each fold (done, total): progress reporting.
using FoldProgress = std::function<void(int, int)>;

// Evaluation.crossValidateModel: k folds of `rows` with Weka's seed-s assignment, a fresh
// learner from make() per fold.
CrossValidation cross_validate(const std::function<std::unique_ptr<Classifier>()>& make, const Dataset& d,
                               const std::vector<int>& rows, int k, long seed, const FoldProgress& progress = {});

}  // namespace learn
