// Internals of the C4.5 learner shared by its growing, pruning and printing files: Weka's
// Distribution (class weights per bag) and the tree node with the training data it keeps.
#pragma once
#include <cmath>
#include <memory>
#include <vector>

#include "tools/learn/dataset.hpp"

namespace learn {

constexpr double kSmall = 1e-6;  // Weka's Utils.SMALL
inline bool eq(double a, double b) { return a - b < kSmall && b - a < kSmall; }
inline bool gr(double a, double b) { return a - b > kSmall; }
inline bool sm(double a, double b) { return b - a > kSmall; }
inline bool gr_or_eq(double a, double b) { return b - a < kSmall || a >= b; }
inline bool sm_or_eq(double a, double b) { return a - b < kSmall || a <= b; }
// x log2 x, 0 below 1e-6 (Weka's logFunc); whole weights up to kLfTable come from a table of the
// same expression, so the result is bit-identical and the gain loop spends no time in log().
constexpr int kLfTable = 1 << 16;
extern const double* const kLfValues;
inline double lf(double x) {
    if (x < 1e-6) return 0;
    if (x < kLfTable) {
        const int i = static_cast<int>(x);
        if (static_cast<double>(i) == x) return kLfValues[i];
    }
    return x * std::log(x) / std::log(2.0);
}

// One instance at a node: its row and its (possibly fractional) weight.
struct Inst {
    int row;
    double w;
};
using Insts = std::vector<Inst>;

struct Dist {
    int bags = 0, classes = 0;
    std::vector<double> per_class_bag, per_bag, per_class;
    double total = 0;

    Dist() = default;
    Dist(int nb, int nc) : bags(nb), classes(nc), per_class_bag(static_cast<std::size_t>(nb * nc)),
                           per_bag(static_cast<std::size_t>(nb)), per_class(static_cast<std::size_t>(nc)) {}
    double& pcb(int b, int c) { return per_class_bag[static_cast<std::size_t>(b * classes + c)]; }
    double pcb(int b, int c) const { return per_class_bag[static_cast<std::size_t>(b * classes + c)]; }
    void add(int b, int c, double w) {
        pcb(b, c) += w;
        per_bag[static_cast<std::size_t>(b)] += w;
        per_class[static_cast<std::size_t>(c)] += w;
        total += w;
    }
    void shift(int from, int to, int c, double w) {
        pcb(from, c) -= w;
        per_bag[static_cast<std::size_t>(from)] -= w;
        pcb(to, c) += w;
        per_bag[static_cast<std::size_t>(to)] += w;
    }
    int max_class() const;
    int max_class(int bag) const;
    int max_bag() const;
    double num_incorrect() const { return total - per_class[static_cast<std::size_t>(max_class())]; }
    double num_incorrect(int bag) const { return per_bag[static_cast<std::size_t>(bag)] - pcb(bag, max_class(bag)); }
    double prob(int c) const { return eq(total, 0) ? 0 : per_class[static_cast<std::size_t>(c)] / total; }
    double prob(int c, int bag) const {
        const double n = per_bag[static_cast<std::size_t>(bag)];
        return gr(n, 0) ? pcb(bag, c) / n : prob(c);
    }
    Dist merged() const;  // one bag holding everything (Weka's Distribution(Distribution))
};

struct C45Node {
    bool leaf = true;
    bool empty = false;
    int attr = -1;
    bool nominal = false;
    double split = 0;  // numeric: branch 0 when smOrEq(x, split)
    Dist dist;         // leaf: one bag; split: one bag per branch
    std::vector<std::unique_ptr<C45Node>> sons;
    Insts train;       // the data that reached the node (kept for subtree raising)

    // Branch of x at this split, -1 when the value is missing.
    int branch(const double* x) const {
        const double v = x[attr];
        if (std::isnan(v)) return -1;
        return nominal ? static_cast<int>(v) : (sm_or_eq(v, split) ? 0 : 1);
    }
};

// Distribution of the instances, one bag.
Dist leaf_dist(const Dataset& d, const Insts& in);
// Weka's resetDistribution: known values by branch, missing ones spread by the known shares.
Dist split_dist(const Dataset& d, const C45Node& n, const Insts& in);
// Weka's split(): the instances per branch, a missing value to every branch by n.dist's shares.
std::vector<Insts> split_insts(const Dataset& d, const C45Node& n, const Insts& in);
// Collapse and prune as J48 does after growing.
void c45_collapse(C45Node& n);
void c45_prune(const Dataset& d, C45Node& n, float cf, bool raising);

}  // namespace learn
