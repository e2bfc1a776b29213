// C4.5 exactly as Weka 3.6's J48 grows, collapses, prunes and prints it (gain ratio with the
// average-gain rule, MDL-corrected numeric splits with data-value thresholds, fractional weights
// for missing values, pessimistic pruning with subtree raising). See docs/learning.md.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "tools/learn/classifier.hpp"

namespace learn {

struct J48Options {
    float confidence = 0.25f;  // -C (Weka keeps it as a float)
    int min_instances = 2;     // -M
    bool unpruned = false;     // -U
    bool subtree_raising = true;  // off with -S
    // Weka's option line for this configuration ("-C 0.25 -M 2", "-U -M 2", "-S -C 0.25 -M 2").
    std::string weka_options() const;
};

struct C45Node;

class J48 final : public Classifier {
public:
    explicit J48(J48Options o = {});
    ~J48() override;
    J48(J48&&) noexcept;
    J48& operator=(J48&&) noexcept;

    void train(const Dataset& d, const std::vector<int>& rows) override;
    void distribution(const double* x, double* out) const override;
    std::string name() const override { return "C4.5"; }

    // J48's toString: "J48 pruned tree\n------------------\n\n<tree>\n\nNumber of Leaves  : \tN\n
    // \nSize of the tree : \tN\n", byte for byte as Weka prints it.
    std::string text() const;
    int leaves() const;
    int size() const;
    const J48Options& options() const { return opt_; }

private:
    J48Options opt_;
    std::unique_ptr<C45Node> root_;
    std::vector<Attribute> attributes_;
    int class_index_ = -1;
    int classes_ = 0;
};

// Weka's Stats.addErrs: extra errors of the upper confidence limit (confidence cf) of e errors
// in n instances. Exposed for the tests.
double c45_add_errors(double n, double e, float cf);
// The standard normal quantile (Weka's Statistics.normalInverse).
double normal_inverse(double p);

}  // namespace learn
