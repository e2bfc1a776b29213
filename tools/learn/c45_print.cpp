// The J48 tree's answers (ClassifierTree.getProbs) and its printed form (J48.toString).
#include <cmath>

#include "tools/learn/c45.hpp"
#include "tools/learn/c45_tree.hpp"
#include "tools/learn/text.hpp"

namespace learn {

namespace {

double probs(const C45Node& n, int c, const double* x, double w) {
    if (n.leaf) return w * n.dist.prob(c);
    const int b = n.branch(x);
    if (b < 0) {
        double p = 0;
        for (int i = 0; i < n.dist.bags; ++i) {
            if (n.sons[static_cast<std::size_t>(i)]->empty) continue;
            const double share = n.dist.per_bag[static_cast<std::size_t>(i)] / n.dist.total;
            p += probs(*n.sons[static_cast<std::size_t>(i)], c, x, share * w);
        }
        return p;
    }
    const C45Node& s = *n.sons[static_cast<std::size_t>(b)];
    if (s.empty) return w * n.dist.prob(c, b);
    return probs(s, c, x, w);
}

std::string label(const Dist& d, int bag, const Attribute& cls) {
    std::string s = cls.values[static_cast<std::size_t>(d.max_class(bag))] + " (" +
                    java_double(std::floor(d.per_bag[static_cast<std::size_t>(bag)] * 100 + 0.5) / 100);
    const double e = d.num_incorrect(bag);
    if (gr(e, 0)) s += "/" + java_double(std::floor(e * 100 + 0.5) / 100);
    return s + ")";
}

void dump(const C45Node& n, int depth, const std::vector<Attribute>& at, const Attribute& cls, std::string& out) {
    const Attribute& a = at[static_cast<std::size_t>(n.attr)];
    for (std::size_t i = 0; i < n.sons.size(); ++i) {
        out += "\n";
        for (int j = 0; j < depth; ++j) out += "|   ";
        out += a.name;
        if (a.nominal) out += " = " + a.values[i];
        else out += (i == 0 ? " <= " : " > ") + weka_double(n.split, 6);
        if (n.sons[i]->leaf) {
            out += ": " + label(n.dist, static_cast<int>(i), cls);
        } else {
            dump(*n.sons[i], depth + 1, at, cls, out);
        }
    }
}

void count(const C45Node& n, int& leaves, int& size) {
    ++size;
    if (n.leaf) ++leaves;
    for (const auto& s : n.sons) count(*s, leaves, size);
}

}  // namespace

void J48::distribution(const double* x, double* out) const {
    for (int c = 0; c < classes_; ++c) out[c] = root_ ? probs(*root_, c, x, 1) : 0;
}

int J48::leaves() const {
    int l = 0, s = 0;
    if (root_) count(*root_, l, s);
    return l;
}

int J48::size() const {
    int l = 0, s = 0;
    if (root_) count(*root_, l, s);
    return s;
}

std::string J48::text() const {
    std::string s = opt_.unpruned ? "J48 unpruned tree\n------------------\n" : "J48 pruned tree\n------------------\n";
    if (!root_) return s + "No classifier built";
    const Attribute& cls = attributes_[static_cast<std::size_t>(class_index_)];
    if (root_->leaf) s += ": " + label(root_->dist, 0, cls);
    else dump(*root_, 0, attributes_, cls, s);
    s += "\n\nNumber of Leaves  : \t" + std::to_string(leaves()) + "\n";
    s += "\nSize of the tree : \t" + std::to_string(size()) + "\n";
    return s;
}

}  // namespace learn
