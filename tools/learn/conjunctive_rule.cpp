// ConjunctiveRule after Weka 3.6's (nominal class): grow one conjunction of antecedents by
// information gain on 2 of 3 stratified folds, prune it by accuracy on the third. See learners.hpp.
#include <algorithm>
#include <cmath>

#include "tools/learn/c45_tree.hpp"
#include "tools/learn/folds.hpp"
#include "tools/learn/learners.hpp"

namespace learn {

namespace {

// ContingencyTables.entropy: entropy (bits) of a class distribution.
double entropy(const std::vector<double>& v) {
    double s = 0, t = 0;
    for (double x : v) {
        if (x > 0) s -= x * std::log(x);
        t += x;
    }
    if (eq(t, 0)) return 0;
    return (s + t * std::log(t)) / (t * std::log(2.0));
}

struct Antd {
    int attr = -1;
    bool nominal = false;
    double split = 0;  // numeric: covered when (le ? x <= split : x > split)
    bool le = true;
    int value = 0;     // nominal: covered when x == value
    double gain = 0, info = 0;
    bool covers(const double* x) const {
        const double v = x[attr];
        if (is_missing(v)) return false;
        if (nominal) return static_cast<int>(v) == value;
        return le ? v <= split : v > split;
    }
};

class ConjunctiveRule final : public Classifier {
public:
    std::string name() const override { return "ConjunctiveRule"; }
    void train(const Dataset& d, const std::vector<int>& rows) override;
    void distribution(const double* x, double* out) const override {
        bool all = true;
        for (const Antd& a : antds_) all = all && a.covers(x);
        const std::vector<double>& src = all ? cnsqt_ : def_;
        double s = 0;
        for (double v : src) s += v;
        for (std::size_t c = 0; c < src.size(); ++c) out[c] = s > 0 ? src[c] / s : 1.0 / static_cast<double>(src.size());
    }

private:
    bool best_numeric(const std::vector<int>& data, int a, double def_info, Antd& out) const;
    bool best_nominal(const std::vector<int>& data, int a, double def_info, Antd& out) const;
    void grow(std::vector<int> data);
    void prune(const std::vector<int>& data);
    std::vector<double> dist(const std::vector<int>& rows) const {
        std::vector<double> v(static_cast<std::size_t>(nc_));
        for (int r : rows) v[static_cast<std::size_t>(d_->class_of(static_cast<std::size_t>(r)))] += 1;
        return v;
    }
    double accurate(const std::vector<int>& rows, int cls) const {
        double n = 0;
        for (int r : rows) n += d_->class_of(static_cast<std::size_t>(r)) == cls;
        return n;
    }

    const Dataset* d_ = nullptr;
    int nc_ = 0;
    double min_no_ = 2;
    std::vector<Antd> antds_;
    std::vector<std::vector<double>> covered_, uncovered_;  // per number of antecedents (0..n)
    std::vector<double> cnsqt_, def_;
};

int max_index(const std::vector<double>& v) {
    int k = 0;
    for (std::size_t i = 1; i < v.size(); ++i)
        if (v[i] > v[static_cast<std::size_t>(k)]) k = static_cast<int>(i);
    return k;
}

bool ConjunctiveRule::best_numeric(const std::vector<int>& data_in, int a, double def_info, Antd& out) const {
    std::vector<int> data;
    for (int r : data_in)
        if (!is_missing(d_->at(static_cast<std::size_t>(r), a))) data.push_back(r);
    std::stable_sort(data.begin(), data.end(), [&](int x, int y) { return d_->at(static_cast<std::size_t>(x), a) < d_->at(static_cast<std::size_t>(y), a); });
    double min_split = 0.1 * static_cast<double>(data_in.size()) / nc_;
    if (sm_or_eq(min_split, min_no_)) min_split = min_no_;
    else if (gr(min_split, 25)) min_split = 25;
    std::vector<double> fst(static_cast<std::size_t>(nc_)), snd = dist(data);
    double fst_n = 0, snd_n = static_cast<double>(data.size());
    if (sm(snd_n, 2 * min_split)) return false;
    out = Antd{a, false, 0, true, 0, 0, 0};
    std::size_t prev = 0;
    for (std::size_t s = 1; s < data.size(); ++s) {
        const double vs = d_->at(static_cast<std::size_t>(data[s]), a), vp = d_->at(static_cast<std::size_t>(data[prev]), a);
        if (!(vs > vp)) continue;
        for (std::size_t y = prev; y < s; ++y) {
            const int c = d_->class_of(static_cast<std::size_t>(data[y]));
            fst[static_cast<std::size_t>(c)] += 1;
            snd[static_cast<std::size_t>(c)] -= 1;
            fst_n += 1;
            snd_n -= 1;
        }
        if (!(sm(fst_n, min_split) || sm(snd_n, min_split))) {
            const double fe = entropy(fst), se = entropy(snd);
            const double whole = static_cast<double>(data_in.size());
            const double fg = fst_n / whole * (def_info - fe), sg = snd_n / whole * (def_info - se);
            const bool first = fg > sg;
            const double g = first ? fg : sg;
            if (gr(g, out.gain)) {
                out.split = (vs + vp) / 2;
                out.le = first;
                out.info = first ? fe : se;
                out.gain = g;
            }
        }
        prev = s;
    }
    return true;
}

bool ConjunctiveRule::best_nominal(const std::vector<int>& data, int a, double def_info, Antd& out) const {
    const std::size_t nv = d_->attributes[static_cast<std::size_t>(a)].values.size();
    std::vector<std::vector<double>> cd(nv, std::vector<double>(static_cast<std::size_t>(nc_)));
    std::vector<double> w(nv);
    for (int r : data) {
        const double v = d_->at(static_cast<std::size_t>(r), a);
        if (is_missing(v)) continue;
        cd[static_cast<std::size_t>(v)][static_cast<std::size_t>(d_->class_of(static_cast<std::size_t>(r)))] += 1;
        w[static_cast<std::size_t>(v)] += 1;
    }
    out = Antd{a, true, 0, true, 0, 0, 0};
    for (std::size_t x = 0; x < nv; ++x) {
        const double e = entropy(cd[x]);
        const double g = w[x] / static_cast<double>(data.size()) * (def_info - e);
        if (gr(g, out.gain) && gr_or_eq(w[x], min_no_)) {
            out.gain = g;
            out.value = static_cast<int>(x);
            out.info = e;
        }
    }
    return true;
}

void ConjunctiveRule::grow(std::vector<int> data) {
    std::vector<double> cov = dist(data), unc(static_cast<std::size_t>(nc_));
    double def_info = entropy(cov);
    covered_ = {cov};
    uncovered_ = {unc};
    std::vector<bool> used(static_cast<std::size_t>(d_->attribute_count()));
    int unused = d_->attribute_count() - 1;
    while (true) {
        Antd best;
        bool found = false;
        for (int a = 0; a < d_->attribute_count(); ++a) {
            if (a == d_->class_index || used[static_cast<std::size_t>(a)]) continue;
            Antd cand;
            const bool ok = d_->attributes[static_cast<std::size_t>(a)].nominal ? best_nominal(data, a, def_info, cand)
                                                                               : best_numeric(data, a, def_info, cand);
            if (ok && gr(cand.gain, found ? best.gain : 0)) {
                best = cand;
                found = true;
            }
        }
        if (!found) break;
        if (best.nominal) {
            used[static_cast<std::size_t>(best.attr)] = true;
            --unused;
        }
        std::vector<int> kept;
        for (int r : data) {
            if (best.covers(d_->row(static_cast<std::size_t>(r)))) {
                kept.push_back(r);
                continue;
            }
            const int c = d_->class_of(static_cast<std::size_t>(r));
            cov[static_cast<std::size_t>(c)] -= 1;
            unc[static_cast<std::size_t>(c)] += 1;
        }
        data.swap(kept);
        antds_.push_back(best);
        covered_.push_back(cov);
        uncovered_.push_back(unc);
        def_info = best.info;
        if (data.empty() || unused == 0) break;
    }
}

void ConjunctiveRule::prune(const std::vector<int>& prune_rows) {
    const double total = static_cast<double>(prune_rows.size());
    const double def_accu = accurate(prune_rows, max_index(covered_[0]));
    const std::size_t n = antds_.size();
    std::vector<double> worth(n);
    std::vector<int> data = prune_rows, other;
    for (std::size_t x = 0; x < n; ++x) {
        if (data.empty()) break;
        std::vector<int> next;
        for (int r : data) (antds_[x].covers(d_->row(static_cast<std::size_t>(r))) ? next : other).push_back(r);
        data.swap(next);
        worth[x] = (accurate(data, max_index(covered_[x + 1])) + accurate(other, max_index(uncovered_[x + 1]))) / total;
    }
    for (std::size_t z = n; z-- > 1;) {
        const double delta = sm(worth[z], 1.0) ? (worth[z] - worth[z - 1]) / worth[z] : worth[z] - worth[z - 1];
        if (!sm_or_eq(delta, 0)) break;
        antds_.pop_back();
        covered_.pop_back();
        uncovered_.pop_back();
    }
    if (antds_.size() == 1) {
        const double delta = sm(worth[0], 1.0) ? (worth[0] - def_accu / total) / worth[0] : worth[0] - def_accu / total;
        if (sm_or_eq(delta, 0)) {
            antds_.clear();
            covered_.resize(1);
            uncovered_.resize(1);
        }
    }
}

void ConjunctiveRule::train(const Dataset& d, const std::vector<int>& rows_in) {
    d_ = &d;
    nc_ = d.class_count();
    antds_.clear();
    std::vector<int> rows;
    for (int r : rows_in)
        if (!d.class_missing(static_cast<std::size_t>(r))) rows.push_back(r);
    const int folds = 3;
    JavaRandom rnd(1);
    randomize(rows, rnd);
    stratify(d, rows, folds);
    const int n = static_cast<int>(rows.size()), f = folds - 1;
    const int size = n / folds + (f < n % folds ? 1 : 0), first = f * (n / folds) + std::min(f, n % folds);
    std::vector<int> grow_rows(rows.begin(), rows.begin() + first), prune_rows(rows.begin() + first, rows.begin() + first + size);
    grow_rows.insert(grow_rows.end(), rows.begin() + first + size, rows.end());
    randomize(grow_rows, rnd);
    grow(grow_rows);
    if (!antds_.empty()) prune(prune_rows);
    cnsqt_ = covered_.back();
    def_ = uncovered_.back();
}

}  // namespace

std::unique_ptr<Classifier> make_conjunctive_rule() { return std::make_unique<ConjunctiveRule>(); }

}  // namespace learn
