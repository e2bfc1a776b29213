// Table 4.2's learners in the thesis's order; see learners.hpp.
#include "tools/learn/learners.hpp"

#include "tools/learn/c45.hpp"

namespace learn {

namespace {
std::unique_ptr<Classifier> make_j48() { return std::make_unique<J48>(); }
}  // namespace

const std::vector<LearnerEntry>& table42_learners() {
    static const std::vector<LearnerEntry> k = {{"Support Vector Machines", make_svm},
                                                {"Artificial Neural Networks", make_mlp},
                                                {"C4.5", make_j48},
                                                {"Naive Bayes", make_naive_bayes},
                                                {"Conjunctive Rules", make_conjunctive_rule}};
    return k;
}

}  // namespace learn
