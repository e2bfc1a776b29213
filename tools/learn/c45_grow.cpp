// Growing the C4.5 tree as Weka's C45ModelSelection and C45Split do. Each node keeps, per numeric
// attribute, its instances sorted by value, and hands each child its share in the same order, so
// the data is sorted once per attribute instead of once per node.
#include <algorithm>

#include "tools/learn/c45.hpp"
#include "tools/learn/c45_tree.hpp"
#include "tools/learn/text.hpp"

namespace learn {

namespace {

struct Sorted {
    double v;
    double w;
    int row;
    int cls;
};
using SortedList = std::vector<Sorted>;

double old_ent(const Dist& d) {
    double s = 0;
    for (double c : d.per_class) s += lf(c);
    return lf(d.total) - s;
}

double new_ent(const Dist& d) {
    double s = 0;
    for (int b = 0; b < d.bags; ++b) {
        for (int c = 0; c < d.classes; ++c) s += lf(d.pcb(b, c));
        s -= lf(d.per_bag[static_cast<std::size_t>(b)]);
    }
    return -s;
}

// InfoGainSplitCrit.splitCritValue: gain of the known part, scaled by the known share.
double info_gain(const Dist& d, double total_w, double old) {
    const double unknown_rate = (total_w - d.total) / total_w;
    const double num = (1 - unknown_rate) * (old - new_ent(d));
    return eq(num, 0) ? 0 : num / d.total;
}

// GainRatioSplitCrit.splitCritValue: gain over the split information (missing as its own bag).
double gain_ratio(const Dist& d, double total_w, double gain) {
    double se = 0;
    if (gr(d.total, 0)) {
        for (double b : d.per_bag) se -= lf(b);
        se -= lf(total_w - d.total);
        se += lf(total_w);
    }
    if (eq(se, 0)) return 0;
    return gain / (se / total_w);
}

struct Candidate {
    bool usable = false;
    double gain = 0, ratio = 0, split = 0;
    Dist dist;
};

class Grower {
public:
    Grower(const Dataset& d, const J48Options& o, const Insts& all);
    std::unique_ptr<C45Node> grow(Insts insts, std::vector<SortedList> sorted);
    std::vector<SortedList> sort_all(const Insts& all) const;

private:
    Candidate numeric(const SortedList& s, double total_w) const;
    Candidate nominal(int a, const Insts& in, double total_w) const;
    double data_threshold(int a, double mid) const;

    const Dataset& d_;
    const Insts& all_;
    J48Options o_;
    int nc_;
    double all_n_;
    bool multi_val_ = true;
    std::vector<std::vector<double>> all_values_;  // per numeric attribute: sorted distinct values
    std::vector<int> route_;                       // scratch: branch per row at the current split
};

Grower::Grower(const Dataset& d, const J48Options& o, const Insts& all)
    : d_(d), all_(all), o_(o), nc_(d.class_count()), all_n_(static_cast<double>(all.size())),
      all_values_(static_cast<std::size_t>(d.attribute_count())), route_(d.rows(), -1) {
    for (int a = 0; a < d.attribute_count(); ++a) {
        if (a == d.class_index) continue;
        const Attribute& at = d.attributes[static_cast<std::size_t>(a)];
        if (!at.nominal || sm(static_cast<double>(at.values.size()), 0.3 * all_n_)) multi_val_ = false;
        if (at.nominal) continue;
        std::vector<double>& v = all_values_[static_cast<std::size_t>(a)];
        for (const Inst& i : all)
            if (!is_missing(d.at(static_cast<std::size_t>(i.row), a))) v.push_back(d.at(static_cast<std::size_t>(i.row), a));
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
    }
}

std::vector<SortedList> Grower::sort_all(const Insts& all) const {
    std::vector<SortedList> s(static_cast<std::size_t>(d_.attribute_count()));
    for (int a = 0; a < d_.attribute_count(); ++a) {
        if (a == d_.class_index || d_.attributes[static_cast<std::size_t>(a)].nominal) continue;
        SortedList& l = s[static_cast<std::size_t>(a)];
        for (const Inst& i : all) {
            const double v = d_.at(static_cast<std::size_t>(i.row), a);
            if (!is_missing(v)) l.push_back(Sorted{v, i.w, i.row, d_.class_of(static_cast<std::size_t>(i.row))});
        }
        std::stable_sort(l.begin(), l.end(), [](const Sorted& x, const Sorted& y) { return x.v < y.v; });
    }
    return s;
}

// C45Split.setSplitPoint: the largest training value (whole training set) <= the midpoint, with
// Weka's tolerant comparisons; where two values lie within SMALL of each other near the
// threshold the answer depends on the data order, so it is then found by Weka's own scan.
double Grower::data_threshold(int a, double mid) const {
    const std::vector<double>& v = all_values_[static_cast<std::size_t>(a)];
    auto it = std::upper_bound(v.begin(), v.end(), mid + 2 * kSmall);
    while (it != v.begin() && !sm_or_eq(*(it - 1), mid)) --it;
    if (it == v.begin()) return -1.7976931348623157e308;
    const std::size_t i = static_cast<std::size_t>(it - v.begin()) - 1;
    if (i == 0 || v[i] - v[i - 1] > 2 * kSmall) return v[i];
    double best = -1.7976931348623157e308;
    for (const Inst& in : all_) {
        const double x = d_.at(static_cast<std::size_t>(in.row), a);
        if (!is_missing(x) && gr(x, best) && sm_or_eq(x, mid)) best = x;
    }
    return best;
}

Candidate Grower::numeric(const SortedList& s, double total_w) const {
    Candidate c;
    Dist dist(2, nc_);
    for (const Sorted& e : s) dist.add(1, e.cls, e.w);
    const std::size_t k = s.size();
    double min_split = 0.1 * dist.total / nc_;
    if (sm_or_eq(min_split, o_.min_instances)) min_split = o_.min_instances;
    else if (gr(min_split, 25)) min_split = 25;
    if (sm(static_cast<double>(k), 2 * min_split)) return c;
    const double def = old_ent(dist);
    std::size_t last = 0;
    long index = 0, split_index = -1;
    double best = 0;
    for (std::size_t next = 1; next < k; ++next) {
        if (!(s[next - 1].v + 1e-5 < s[next].v)) continue;
        for (std::size_t i = last; i < next; ++i) dist.shift(1, 0, s[i].cls, s[i].w);
        if (gr_or_eq(dist.per_bag[0], min_split) && gr_or_eq(dist.per_bag[1], min_split)) {
            const double g = info_gain(dist, total_w, def);
            if (gr(g, best)) {
                best = g;
                split_index = static_cast<long>(next) - 1;
            }
            ++index;
        }
        last = next;
    }
    if (index == 0) return c;
    best -= std::log(static_cast<double>(index)) / std::log(2.0) / total_w;
    if (sm_or_eq(best, 0)) return c;
    const std::size_t si = static_cast<std::size_t>(split_index);
    c.split = (s[si + 1].v + s[si].v) / 2;
    if (c.split == s[si + 1].v) c.split = s[si].v;
    c.dist = Dist(2, nc_);
    for (std::size_t i = 0; i < k; ++i) c.dist.add(i <= si ? 0 : 1, s[i].cls, s[i].w);
    c.gain = best;
    c.ratio = gain_ratio(c.dist, total_w, best);
    c.usable = true;
    return c;
}

Candidate Grower::nominal(int a, const Insts& in, double total_w) const {
    Candidate c;
    const int nv = static_cast<int>(d_.attributes[static_cast<std::size_t>(a)].values.size());
    Dist dist(nv, nc_);
    for (const Inst& i : in) {
        const double v = d_.at(static_cast<std::size_t>(i.row), a);
        if (!is_missing(v)) dist.add(static_cast<int>(v), d_.class_of(static_cast<std::size_t>(i.row)), i.w);
    }
    int heavy = 0;
    for (double b : dist.per_bag)
        if (gr_or_eq(b, o_.min_instances)) ++heavy;
    if (heavy < 2) return c;
    c.gain = info_gain(dist, total_w, old_ent(dist));
    c.ratio = gain_ratio(dist, total_w, c.gain);
    c.dist = std::move(dist);
    c.usable = true;
    return c;
}

std::unique_ptr<C45Node> Grower::grow(Insts insts, std::vector<SortedList> sorted) {
    auto node = std::make_unique<C45Node>();
    node->dist = leaf_dist(d_, insts);
    const Dist& check = node->dist;
    const double total_w = check.total;
    node->empty = eq(total_w, 0);
    node->train = std::move(insts);
    if (sm(total_w, 2.0 * o_.min_instances) || eq(total_w, check.per_class[static_cast<std::size_t>(check.max_class())]))
        return node;
    const int na = d_.attribute_count();
    std::vector<Candidate> cand(static_cast<std::size_t>(na));
    double avg = 0;
    int valid = 0;
    for (int a = 0; a < na; ++a) {
        if (a == d_.class_index) continue;
        const Attribute& at = d_.attributes[static_cast<std::size_t>(a)];
        Candidate& c = cand[static_cast<std::size_t>(a)];
        c = at.nominal ? nominal(a, node->train, total_w) : numeric(sorted[static_cast<std::size_t>(a)], total_w);
        if (c.usable && (!at.nominal || multi_val_ || sm(static_cast<double>(at.values.size()), 0.3 * all_n_))) {
            avg += c.gain;
            ++valid;
        }
    }
    if (valid == 0) return node;
    avg /= valid;
    int best = -1;
    double min_result = 0;
    for (int a = 0; a < na; ++a) {
        const Candidate& c = cand[static_cast<std::size_t>(a)];
        if (a == d_.class_index || !c.usable) continue;
        if (c.gain >= avg - 1e-3 && gr(c.ratio, min_result)) {
            best = a;
            min_result = c.ratio;
        }
    }
    if (best < 0 || eq(min_result, 0)) return node;
    Candidate& c = cand[static_cast<std::size_t>(best)];
    node->leaf = false;
    node->attr = best;
    node->nominal = d_.attributes[static_cast<std::size_t>(best)].nominal;
    node->split = node->nominal ? 0 : data_threshold(best, c.split);
    node->dist = split_dist(d_, *node, node->train);  // known by branch, missing spread by shares
    std::vector<Insts> parts = split_insts(d_, *node, node->train);
    const int nb = node->dist.bags;
    // The children's sorted lists, in the parent's order.
    for (const Inst& i : node->train) route_[static_cast<std::size_t>(i.row)] = node->branch(d_.row(static_cast<std::size_t>(i.row)));
    std::vector<double> share(static_cast<std::size_t>(nb));
    for (int b = 0; b < nb; ++b) share[static_cast<std::size_t>(b)] = node->dist.per_bag[static_cast<std::size_t>(b)] / node->dist.total;
    std::vector<std::vector<SortedList>> kids(static_cast<std::size_t>(nb), std::vector<SortedList>(static_cast<std::size_t>(na)));
    for (int a = 0; a < na; ++a) {
        for (const Sorted& e : sorted[static_cast<std::size_t>(a)]) {
            const int r = route_[static_cast<std::size_t>(e.row)];
            if (r >= 0) {
                kids[static_cast<std::size_t>(r)][static_cast<std::size_t>(a)].push_back(e);
                continue;
            }
            for (int b = 0; b < nb; ++b)
                if (gr(share[static_cast<std::size_t>(b)], 0))
                    kids[static_cast<std::size_t>(b)][static_cast<std::size_t>(a)].push_back(Sorted{e.v, e.w * share[static_cast<std::size_t>(b)], e.row, e.cls});
        }
        SortedList().swap(sorted[static_cast<std::size_t>(a)]);
    }
    for (int b = 0; b < nb; ++b)
        node->sons.push_back(grow(std::move(parts[static_cast<std::size_t>(b)]), std::move(kids[static_cast<std::size_t>(b)])));
    return node;
}

}  // namespace

std::string J48Options::weka_options() const {
    std::string s;
    if (unpruned) {
        s += "-U ";
    } else {
        if (!subtree_raising) s += "-S ";
        s += "-C " + java_float(confidence) + " ";
    }
    return s + "-M " + std::to_string(min_instances) + " ";
}

J48::J48(J48Options o) : opt_(o) {}
J48::~J48() = default;
J48::J48(J48&&) noexcept = default;
J48& J48::operator=(J48&&) noexcept = default;

void J48::train(const Dataset& d, const std::vector<int>& rows) {
    attributes_ = d.attributes;
    class_index_ = d.class_index;
    classes_ = d.class_count();
    Insts all;
    all.reserve(rows.size());
    for (int r : rows)
        if (!d.class_missing(static_cast<std::size_t>(r))) all.push_back(Inst{r, 1.0});
    Grower g(d, opt_, all);
    std::vector<SortedList> sorted = g.sort_all(all);
    root_ = g.grow(all, std::move(sorted));
    c45_collapse(*root_);
    if (!opt_.unpruned) c45_prune(d, *root_, opt_.confidence, opt_.subtree_raising);
}

}  // namespace learn
