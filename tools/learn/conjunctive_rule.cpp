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

// The rule learner's own entropy of counts v summing to sum (0 for an empty bag).
double entropy(const std::vector<double>& v, double sum) {
    if (sm_or_eq(sum, 1e-6)) return 0;
    double e = 0;
    for (double x : v)
        if (!eq(x, 0)) e -= x * std::log(x) / std::log(2.0);
    return (e + sum * std::log(sum) / std::log(2.0)) / sum;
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
        if (nominal) return eq(v, value);
        return le ? sm_or_eq(v, split) : gr(v, split);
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
        for (std::size_t c = 0; c < src.size(); ++c) out[c] = s > 0 ? src[c] / s : 0;
    }

private:
    // Weka's splitData: the best antecedent on attribute a for the data still covered, scored by
    // the weighted entropy of covered against everything else (uncovered so far included).
    bool best_numeric(const std::vector<int>& data, int a, double def_info, const std::vector<double>& unc, Antd& out) const;
    bool best_nominal(const std::vector<int>& data, int a, double def_info, const std::vector<double>& unc, Antd& out) const;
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

bool ConjunctiveRule::best_numeric(const std::vector<int>& data_in, int a, double def_info,
                                   const std::vector<double>& unc, Antd& out) const {
    std::vector<int> data;
    std::vector<double> fst(static_cast<std::size_t>(nc_)), snd(fst), missing(fst);
    for (int r : data_in) {
        const int c = d_->class_of(static_cast<std::size_t>(r));
        if (is_missing(d_->at(static_cast<std::size_t>(r), a))) missing[static_cast<std::size_t>(c)] += 1;
        else data.push_back(r);
    }
    std::stable_sort(data.begin(), data.end(), [&](int x, int y) { return d_->at(static_cast<std::size_t>(x), a) < d_->at(static_cast<std::size_t>(y), a); });
    const double sum = static_cast<double>(data_in.size());
    double min_split = 0.1 * sum / nc_;
    if (sm_or_eq(min_split, min_no_)) min_split = min_no_;
    else if (gr(min_split, 25)) min_split = 25;
    for (int r : data) snd[static_cast<std::size_t>(d_->class_of(static_cast<std::size_t>(r)))] += 1;
    double fst_n = 0, snd_n = static_cast<double>(data.size());
    if (sm(snd_n, 2 * min_split) || data.empty()) return false;
    double whole = sum;
    for (double u : unc) whole += u;
    out = Antd{a, false, d_->at(static_cast<std::size_t>(data.back()), a), true, 0, 0, def_info};
    auto info_of = [&](const std::vector<double>& in, double in_n, const std::vector<double>& rest) {
        std::vector<double> other(static_cast<std::size_t>(nc_));
        for (int z = 0; z < nc_; ++z)
            other[static_cast<std::size_t>(z)] = unc[static_cast<std::size_t>(z)] + rest[static_cast<std::size_t>(z)] + missing[static_cast<std::size_t>(z)];
        const double other_n = whole - in_n;
        return (entropy(in, in_n) * in_n + entropy(other, other_n) * other_n) / whole;
    };
    std::size_t prev = 0;
    for (std::size_t s = 1; s < data.size(); ++s) {
        const double vs = d_->at(static_cast<std::size_t>(data[s]), a), vp = d_->at(static_cast<std::size_t>(data[prev]), a);
        if (eq(vs, vp)) continue;
        for (std::size_t y = prev; y < s; ++y) {
            const int c = d_->class_of(static_cast<std::size_t>(data[y]));
            fst[static_cast<std::size_t>(c)] += 1;
            snd[static_cast<std::size_t>(c)] -= 1;
            fst_n += 1;
            snd_n -= 1;
        }
        if (!(sm(fst_n, min_split) || sm(snd_n, min_split))) {
            const double fe = entropy(fst, fst_n), se = entropy(snd, snd_n);
            const double fi = info_of(fst, fst_n, snd), si = info_of(snd, snd_n, fst);
            const double fg = def_info - fi, sg = def_info - si;
            const bool first = gr(fg, sg) || (eq(fg, sg) && sm(fe, se));
            const double g = first ? fg : sg;
            if (gr(g, out.gain)) {
                out.split = (vs + vp) / 2;
                out.le = first;
                out.info = first ? fi : si;
                out.gain = g;
            }
        }
        prev = s;
    }
    return true;
}

bool ConjunctiveRule::best_nominal(const std::vector<int>& data, int a, double def_info,
                                   const std::vector<double>& unc, Antd& out) const {
    const std::size_t nv = d_->attributes[static_cast<std::size_t>(a)].values.size();
    std::vector<std::vector<double>> stats(nv, std::vector<double>(static_cast<std::size_t>(nc_)));
    std::vector<double> cover(nv), all(static_cast<std::size_t>(nc_));
    for (int r : data) {
        const double v = d_->at(static_cast<std::size_t>(r), a);
        const std::size_t c = static_cast<std::size_t>(d_->class_of(static_cast<std::size_t>(r)));
        all[c] += 1;
        if (is_missing(v)) continue;
        stats[static_cast<std::size_t>(v)][c] += 1;
        cover[static_cast<std::size_t>(v)] += 1;
    }
    double whole = static_cast<double>(data.size());
    for (double u : unc) whole += u;
    int heavy = 0;
    for (double c : cover) heavy += gr_or_eq(c, min_no_);
    if (heavy < 2) return false;
    out = Antd{a, true, 0, true, 0, 0, 0};
    double min_entropy = 1.7976931348623157e308;
    for (std::size_t x = 0; x < nv; ++x) {
        const double t = cover[x];
        if (sm(t, min_no_)) continue;
        std::vector<double> other(static_cast<std::size_t>(nc_));
        for (int y = 0; y < nc_; ++y)
            other[static_cast<std::size_t>(y)] = all[static_cast<std::size_t>(y)] - stats[x][static_cast<std::size_t>(y)] + unc[static_cast<std::size_t>(y)];
        const double e = entropy(stats[x], t);
        const double g = def_info - (e * t + entropy(other, whole - t) * (whole - t)) / whole;
        if (gr(g, out.gain) || (eq(g, out.gain) && sm(e, min_entropy))) {
            out.value = static_cast<int>(x);
            out.gain = g;
            out.info = def_info - g;  // the information left: the next antecedent's default
            min_entropy = e;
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
    int unused = d_->attribute_count();  // Weka counts the class attribute too
    while (true) {
        Antd best;
        bool found = false;
        for (int a = 0; a < d_->attribute_count(); ++a) {
            if (a == d_->class_index || used[static_cast<std::size_t>(a)]) continue;
            Antd cand;
            const bool ok = d_->attributes[static_cast<std::size_t>(a)].nominal ? best_nominal(data, a, def_info, unc, cand)
                                                                               : best_numeric(data, a, def_info, unc, cand);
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
    const double def_accu = accurate(prune_rows, max_index(covered_[0])) / total;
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
        const double delta = sm(worth[0], 1.0) ? (worth[0] - def_accu) / worth[0] : worth[0] - def_accu;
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
