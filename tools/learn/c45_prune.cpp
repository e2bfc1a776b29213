// Weka's Distribution bookkeeping, J48's collapse and its pessimistic pruning with subtree
// raising (C45PruneableClassifierTree), and Stats.addErrs.
#include <algorithm>
#include <cmath>

#include "tools/learn/c45.hpp"
#include "tools/learn/c45_tree.hpp"

namespace learn {

namespace {
const double* make_lf_table() {
    static double t[kLfTable];
    t[0] = 0;
    for (int i = 1; i < kLfTable; ++i) {
        const double x = i;
        t[i] = x * std::log(x) / std::log(2.0);
    }
    return t;
}
}  // namespace

const double* const kLfValues = make_lf_table();

int Dist::max_class() const {
    double m = 0;
    int k = 0;
    for (int c = 0; c < classes; ++c)
        if (gr(per_class[static_cast<std::size_t>(c)], m)) {
            m = per_class[static_cast<std::size_t>(c)];
            k = c;
        }
    return k;
}

int Dist::max_class(int bag) const {
    if (!gr(per_bag[static_cast<std::size_t>(bag)], 0)) return max_class();
    double m = 0;
    int k = 0;
    for (int c = 0; c < classes; ++c)
        if (gr(pcb(bag, c), m)) {
            m = pcb(bag, c);
            k = c;
        }
    return k;
}

int Dist::max_bag() const {
    double m = 0;
    int k = -1;
    for (int b = 0; b < bags; ++b)
        if (gr_or_eq(per_bag[static_cast<std::size_t>(b)], m)) {
            m = per_bag[static_cast<std::size_t>(b)];
            k = b;
        }
    return k;
}

Dist Dist::merged() const {
    Dist m(1, classes);
    m.per_class = per_class;
    m.per_class_bag = per_class;
    m.per_bag[0] = total;
    m.total = total;
    return m;
}

Dist leaf_dist(const Dataset& d, const Insts& in) {
    Dist r(1, d.class_count());
    for (const Inst& i : in) r.add(0, d.class_of(static_cast<std::size_t>(i.row)), i.w);
    return r;
}

Dist split_dist(const Dataset& d, const C45Node& n, const Insts& in) {
    const int nb = n.nominal ? static_cast<int>(d.attributes[static_cast<std::size_t>(n.attr)].values.size()) : 2;
    Dist r(nb, d.class_count());
    for (const Inst& i : in) {
        const int b = n.branch(d.row(static_cast<std::size_t>(i.row)));
        if (b >= 0) r.add(b, d.class_of(static_cast<std::size_t>(i.row)), i.w);
    }
    std::vector<double> share(static_cast<std::size_t>(nb));
    for (int b = 0; b < nb; ++b)
        share[static_cast<std::size_t>(b)] = eq(r.total, 0) ? 1.0 / nb : r.per_bag[static_cast<std::size_t>(b)] / r.total;
    for (const Inst& i : in) {
        if (n.branch(d.row(static_cast<std::size_t>(i.row))) >= 0) continue;
        const int c = d.class_of(static_cast<std::size_t>(i.row));
        r.per_class[static_cast<std::size_t>(c)] += i.w;
        r.total += i.w;
        for (int b = 0; b < nb; ++b) {
            const double w = share[static_cast<std::size_t>(b)] * i.w;
            r.pcb(b, c) += w;
            r.per_bag[static_cast<std::size_t>(b)] += w;
        }
    }
    return r;
}

std::vector<Insts> split_insts(const Dataset& d, const C45Node& n, const Insts& in) {
    std::vector<Insts> out(static_cast<std::size_t>(n.dist.bags));
    for (const Inst& i : in) {
        const int b = n.branch(d.row(static_cast<std::size_t>(i.row)));
        if (b >= 0) {
            out[static_cast<std::size_t>(b)].push_back(i);
            continue;
        }
        for (int j = 0; j < n.dist.bags; ++j) {
            const double share = n.dist.per_bag[static_cast<std::size_t>(j)] / n.dist.total;
            if (gr(share, 0)) out[static_cast<std::size_t>(j)].push_back(Inst{i.row, share * i.w});
        }
    }
    return out;
}

namespace {

double training_errors(const C45Node& n) {
    if (n.leaf) return n.dist.num_incorrect();
    double e = 0;
    for (const auto& s : n.sons) e += training_errors(*s);
    return e;
}

void make_leaf(C45Node& n) {
    n.sons.clear();
    n.leaf = true;
    n.dist = n.dist.merged();
}

double estimated(const Dist& d, float cf) {
    if (eq(d.total, 0)) return 0;
    return d.num_incorrect() + c45_add_errors(d.total, d.num_incorrect(), cf);
}

double estimated_tree(const C45Node& n, float cf) {
    if (n.leaf) return estimated(n.dist, cf);
    double e = 0;
    for (const auto& s : n.sons) e += estimated_tree(*s, cf);
    return e;
}

// Errors when `data` is pushed down n's subtree (getEstimatedErrorsForBranch).
double estimated_branch(const Dataset& d, const C45Node& n, const Insts& data, float cf) {
    if (n.leaf) return estimated(leaf_dist(d, data), cf);
    C45Node probe;  // n's test with the distribution of `data`, for the missing-value shares
    probe.attr = n.attr;
    probe.nominal = n.nominal;
    probe.split = n.split;
    probe.dist = split_dist(d, n, data);
    const std::vector<Insts> parts = split_insts(d, probe, data);
    double e = 0;
    for (std::size_t i = 0; i < n.sons.size(); ++i) e += estimated_branch(d, *n.sons[i], parts[i], cf);
    return e;
}

// newDistribution: the subtree's distributions recomputed from `data`.
void new_distribution(const Dataset& d, C45Node& n, Insts data) {
    n.dist = n.leaf ? leaf_dist(d, data) : split_dist(d, n, data);
    if (!n.leaf) {
        std::vector<Insts> parts = split_insts(d, n, data);
        for (std::size_t i = 0; i < n.sons.size(); ++i) new_distribution(d, *n.sons[i], std::move(parts[i]));
    } else {
        double w = 0;
        for (const Inst& i : data) w += i.w;
        if (!eq(w, 0)) n.empty = false;
    }
    n.train = std::move(data);
}

}  // namespace

void c45_collapse(C45Node& n) {
    if (n.leaf) return;
    if (training_errors(n) >= n.dist.num_incorrect() - 1e-3) {
        make_leaf(n);
        return;
    }
    for (auto& s : n.sons) c45_collapse(*s);
}

void c45_prune(const Dataset& d, C45Node& n, float cf, bool raising) {
    if (n.leaf) return;
    for (auto& s : n.sons) c45_prune(d, *s, cf, raising);
    const int largest = n.dist.max_bag();
    const double e_branch = raising ? estimated_branch(d, *n.sons[static_cast<std::size_t>(largest)], n.train, cf)
                                    : 1.7976931348623157e308;
    const double e_leaf = estimated(n.dist, cf);
    const double e_tree = estimated_tree(n, cf);
    if (sm_or_eq(e_leaf, e_tree + 0.1) && sm_or_eq(e_leaf, e_branch + 0.1)) {
        make_leaf(n);
        return;
    }
    if (sm_or_eq(e_branch, e_tree + 0.1)) {
        std::unique_ptr<C45Node> big = std::move(n.sons[static_cast<std::size_t>(largest)]);
        n.sons = std::move(big->sons);
        n.leaf = big->leaf;
        n.attr = big->attr;
        n.nominal = big->nominal;
        n.split = big->split;
        n.dist = std::move(big->dist);
        new_distribution(d, n, std::move(n.train));
        c45_prune(d, n, cf, raising);
    }
}

double normal_inverse(double p) {
    if (p <= 0) return -INFINITY;
    if (p >= 1) return INFINITY;
    // Acklam's rational approximation, then Newton steps on erfc to full double precision.
    static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                               1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                               6.680131188771972e+01, -1.328068155288572e+01};
    static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                               -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
    static const double dd[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                3.754408661907416e+00};
    double x;
    if (p < 0.02425) {
        const double q = std::sqrt(-2 * std::log(p));
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((dd[0] * q + dd[1]) * q + dd[2]) * q + dd[3]) * q + 1);
    } else if (p <= 1 - 0.02425) {
        const double q = p - 0.5, r = q * q;
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
    } else {
        const double q = std::sqrt(-2 * std::log(1 - p));
        x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((dd[0] * q + dd[1]) * q + dd[2]) * q + dd[3]) * q + 1);
    }
    for (int k = 0; k < 3; ++k) {
        const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
        const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
        x = x - u / (1 + x * u / 2);
    }
    return x;
}

double c45_add_errors(double n, double e, float cf) {
    if (cf > 0.5f) return 0;  // Weka refuses such confidences
    if (e < 1) {
        const double base = n * (1 - std::pow(static_cast<double>(cf), 1 / n));
        if (e == 0) return base;
        return base + e * (c45_add_errors(n, 1, cf) - base);
    }
    if (e + 0.5 >= n) return std::max(n - e, 0.0);
    const double z = normal_inverse(static_cast<double>(1.0f - cf));
    const double f = (e + 0.5) / n;
    const double r = (f + z * z / (2 * n) + z * std::sqrt(f / n - f * f / n + z * z / (4 * n * n))) / (1 + z * z / n);
    return r * n - e;
}

}  // namespace learn
