// The other learners of the thesis's Table 4.2, on the same Classifier interface as J48:
// naive Bayes and ConjunctiveRule written after Weka's, SVM and MLP from OpenCV's ml module
// configured like Weka's SMO and MultilayerPerceptron defaults.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "tools/learn/classifier.hpp"

namespace learn {

// Weka's NaiveBayes: per class, a Gaussian per numeric attribute (values rounded to the
// attribute's precision, the mean gap between sorted distinct training values), Laplace counts
// for nominal values and for the class prior; missing values skipped.
std::unique_ptr<Classifier> make_naive_bayes();
// Weka's ConjunctiveRule (defaults: 3 folds, min weight 2, seed 1): one rule grown by
// information gain on 2 of 3 stratified folds, pruned by accuracy on the third, the default
// distribution for what the rule does not cover.
std::unique_ptr<Classifier> make_conjunctive_rule();
// Weka's SMO defaults: missing values replaced by mean/mode, nominal -> binary, inputs scaled to
// [0, 1], linear kernel, C = 1, one-vs-one (cv::ml::SVM C_SVC).
std::unique_ptr<Classifier> make_svm();
// Weka's MultilayerPerceptron defaults: inputs scaled to [-1, 1], one hidden layer of
// (attributes + classes) / 2 sigmoid units, backpropagation with learning rate 0.3 and
// momentum 0.2 for 500 epochs (cv::ml::ANN_MLP, seeded for repeatable results).
std::unique_ptr<Classifier> make_mlp();

struct LearnerEntry {
    const char* name;  // as Table 4.2 names it
    std::unique_ptr<Classifier> (*make)();
};
// Table 4.2's rows in the thesis's order.
const std::vector<LearnerEntry>& table42_learners();

}  // namespace learn
