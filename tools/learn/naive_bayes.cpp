// Naive Bayes as Weka 3.6's NaiveBayes (NormalEstimator, DiscreteEstimator); see learners.hpp.
#include <algorithm>
#include <cmath>

#include "tools/learn/learners.hpp"

namespace learn {

namespace {

struct Normal {
    double precision = 0.01, sum_w = 0, sum = 0, sum_sq = 0, mean = 0, sd = 0.01 / 6;
    double round(double x) const { return precision * std::rint(x / precision); }
    void add(double x, double w) {
        x = round(x);
        sum_w += w;
        sum += x * w;
        sum_sq += x * x * w;
        if (sum_w > 0) {
            mean = sum / sum_w;
            const double s = std::sqrt(std::fabs(sum_sq - mean * sum) / sum_w);
            if (s > 1e-10) sd = std::max(precision / 6, s);
        }
    }
    double p(double x) const {
        x = round(x);
        if (sum_w == 0) return 0;
        const double lo = (x - mean - precision / 2) / sd, hi = (x - mean + precision / 2) / sd;
        return 0.5 * std::erfc(-hi / std::sqrt(2.0)) - 0.5 * std::erfc(-lo / std::sqrt(2.0));
    }
};

class NaiveBayes final : public Classifier {
public:
    std::string name() const override { return "NaiveBayes"; }

    void train(const Dataset& d, const std::vector<int>& rows_in) override {
        d_ = &d;
        nc_ = d.class_count();
        const int na = d.attribute_count();
        std::vector<int> rows;
        for (int r : rows_in)
            if (!d.class_missing(static_cast<std::size_t>(r))) rows.push_back(r);
        prior_.assign(static_cast<std::size_t>(nc_), 1.0);
        normal_.assign(static_cast<std::size_t>(na * nc_), Normal{});
        counts_.assign(static_cast<std::size_t>(na), {});
        for (int a = 0; a < na; ++a) {
            if (a == d.class_index) continue;
            const Attribute& at = d.attributes[static_cast<std::size_t>(a)];
            if (at.nominal) {
                counts_[static_cast<std::size_t>(a)].assign(static_cast<std::size_t>(nc_) * at.values.size(), 1.0);
                continue;
            }
            std::vector<double> v;
            for (int r : rows)
                if (!is_missing(d.at(static_cast<std::size_t>(r), a))) v.push_back(d.at(static_cast<std::size_t>(r), a));
            std::sort(v.begin(), v.end());
            double gaps = 0;
            int distinct = 0;
            for (std::size_t i = 1; i < v.size(); ++i)
                if (v[i] != v[i - 1]) {
                    gaps += v[i] - v[i - 1];
                    ++distinct;
                }
            const double prec = distinct > 0 ? gaps / distinct : 0.01;
            for (int c = 0; c < nc_; ++c) {
                Normal& n = normal_[static_cast<std::size_t>(a * nc_ + c)];
                n.precision = prec;
                n.sd = prec / 6;
            }
        }
        for (int r : rows) {
            const int c = d.class_of(static_cast<std::size_t>(r));
            prior_[static_cast<std::size_t>(c)] += 1;
            for (int a = 0; a < na; ++a) {
                const double x = d.at(static_cast<std::size_t>(r), a);
                if (a == d.class_index || is_missing(x)) continue;
                if (d.attributes[static_cast<std::size_t>(a)].nominal)
                    counts_[static_cast<std::size_t>(a)][static_cast<std::size_t>(c) * d.attributes[static_cast<std::size_t>(a)].values.size() + static_cast<std::size_t>(x)] += 1;
                else
                    normal_[static_cast<std::size_t>(a * nc_ + c)].add(x, 1);
            }
        }
    }

    void distribution(const double* x, double* out) const override {
        const Dataset& d = *d_;
        double prior_sum = 0;
        for (double p : prior_) prior_sum += p;
        double max = 0;
        for (int c = 0; c < nc_; ++c) out[c] = prior_[static_cast<std::size_t>(c)] / prior_sum;
        for (int a = 0; a < d.attribute_count(); ++a) {
            if (a == d.class_index || is_missing(x[a])) continue;
            const Attribute& at = d.attributes[static_cast<std::size_t>(a)];
            max = 0;
            for (int c = 0; c < nc_; ++c) {
                double p;
                if (at.nominal) {
                    const std::vector<double>& k = counts_[static_cast<std::size_t>(a)];
                    const std::size_t nv = at.values.size();
                    double s = 0;
                    for (std::size_t v = 0; v < nv; ++v) s += k[static_cast<std::size_t>(c) * nv + v];
                    p = k[static_cast<std::size_t>(c) * nv + static_cast<std::size_t>(x[a])] / s;
                } else {
                    p = normal_[static_cast<std::size_t>(a * nc_ + c)].p(x[a]);
                }
                out[c] *= std::max(1e-75, p);
                max = std::max(max, out[c]);
            }
            if (max > 0 && max < 1e-75)
                for (int c = 0; c < nc_; ++c) out[c] *= 1e75;
        }
        double s = 0;
        for (int c = 0; c < nc_; ++c) s += out[c];
        for (int c = 0; c < nc_; ++c) out[c] = s > 0 ? out[c] / s : 0;
    }

private:
    const Dataset* d_ = nullptr;
    int nc_ = 0;
    std::vector<double> prior_;
    std::vector<Normal> normal_;
    std::vector<std::vector<double>> counts_;
};

}  // namespace

std::unique_ptr<Classifier> make_naive_bayes() { return std::make_unique<NaiveBayes>(); }

}  // namespace learn
