// The J48 tree once read: J48-style routing (classify, leaf_of), reachability, the schema table.
// The reader that fills it is behaviors/j48_parser.cpp (structure) and j48_text.cpp (lines).
#include "behaviors/j48.hpp"

#include <cmath>

namespace behaviors {

int NumericSchema::attribute_index(std::string_view name) const {
    for (int i = 0; i < count_; ++i)
        if (name == names_[i]) return i;
    return -1;
}

void J48Tree::clear() {
    count_ = leaves_ = classes_ = 0;
    attributes_ = 0;
}

int J48Tree::class_index(std::string_view label) const {
    for (int c = 0; c < classes_; ++c)
        if (label == labels_[c]) return c;
    return -1;
}

int J48Tree::leaf_of(const double* x) const {
    if (count_ == 0) return -1;
    int i = 0;
    while (nodes_[i].kind != J48NodeKind::leaf) {
        const J48Node& n = nodes_[i];
        const double v = x[n.attr];
        if (std::isnan(v)) return -1;
        int c = n.first_child;
        if (n.kind == J48NodeKind::numeric) {
            // J48's Utils.smOrEq(v, threshold): within SMALL above the threshold still goes left.
            const bool left = v <= n.threshold || v - n.threshold < kSmall;
            if (!left) c = nodes_[c].next_sibling;
        } else {
            // A nominal value is a value index: anything but a whole number in the range an edge
            // can hold is no branch's (and must not reach the int conversion).
            if (!(v >= 0 && v <= INT16_MAX) || v != std::floor(v)) return -1;
            const int vi = static_cast<int>(v);
            while (c >= 0 && nodes_[c].edge_value != vi) c = nodes_[c].next_sibling;
            if (c < 0) return -1;
        }
        i = c;
    }
    return i;
}

int J48Tree::classify(const double* x) const {
    const int leaf = leaf_of(x);
    return leaf < 0 ? -1 : nodes_[leaf].cls;
}

bool J48Tree::reachable(int i) const {
    // Walk to the root collecting, per edge, the interval [lo, hi) the edge admits; any numeric
    // attribute whose intervals do not overlap makes the node unreachable.
    for (int a = i; nodes_[a].parent >= 0; a = nodes_[a].parent) {
        const J48Node& pa = nodes_[nodes_[a].parent];
        if (pa.kind != J48NodeKind::numeric) continue;
        double lo = -INFINITY, hi = INFINITY;
        for (int b = i; nodes_[b].parent >= 0; b = nodes_[b].parent) {
            const J48Node& pb = nodes_[nodes_[b].parent];
            if (pb.kind != J48NodeKind::numeric || pb.attr != pa.attr) continue;
            const double cut = pb.threshold + kSmall;
            if (nodes_[b].edge_branch == 0)
                hi = std::fmin(hi, cut);
            else
                lo = std::fmax(lo, cut);
        }
        if (lo >= hi) return false;
    }
    return true;
}

}  // namespace behaviors
