// What every learner of the Table 4.2 comparison offers: train on rows of a dataset, answer a
// class distribution for one row of values (NaN = missing), as Weka's Classifier does.
#pragma once
#include <string>
#include <vector>

#include "tools/learn/dataset.hpp"

namespace learn {

class Classifier {
public:
    virtual ~Classifier() = default;
    // Trains on the given rows of d, in that order (the order matters to some learners, as in Weka).
    virtual void train(const Dataset& d, const std::vector<int>& rows) = 0;
    // Class probabilities for the values x[0..attribute_count) into out[0..class_count).
    virtual void distribution(const double* x, double* out) const = 0;
    virtual std::string name() const = 0;
};

}  // namespace learn
