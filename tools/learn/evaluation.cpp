// Weka's Evaluation arithmetic and layout; see evaluation.hpp.
#include "tools/learn/evaluation.hpp"

#include <cmath>

#include "tools/learn/text.hpp"

namespace learn {

Evaluation::Evaluation(const Dataset& d)
    : nc_(d.class_count()), names_(d.class_attribute().values), matrix_(static_cast<std::size_t>(nc_ * nc_)),
      priors_(static_cast<std::size_t>(nc_)) {
    set_priors(d, all_rows(d));
}

void Evaluation::set_priors(const Dataset& d, const std::vector<int>& train) {
    priors_.assign(static_cast<std::size_t>(nc_), 1.0);
    priors_sum_ = nc_;
    for (int r : train) {
        if (d.class_missing(static_cast<std::size_t>(r))) continue;
        priors_[static_cast<std::size_t>(d.class_of(static_cast<std::size_t>(r)))] += 1;
        priors_sum_ += 1;
    }
}

void Evaluation::add(const std::vector<double>& dist, int actual, double weight) {
    if (actual < 0) {
        missing_class_ += weight;
        return;
    }
    int predicted = -1;
    double best = 0;
    for (int i = 0; i < nc_; ++i)
        if (dist[static_cast<std::size_t>(i)] > best) {
            predicted = i;
            best = dist[static_cast<std::size_t>(i)];
        }
    with_class_ += weight;
    if (predicted < 0) {
        unclassified_ += weight;
        return;
    }
    double sa = 0, ss = 0, pa = 0, ps = 0;
    for (int i = 0; i < nc_; ++i) {
        const double act = i == actual ? 1 : 0;
        double diff = dist[static_cast<std::size_t>(i)] - act;
        sa += std::fabs(diff);
        ss += diff * diff;
        diff = priors_[static_cast<std::size_t>(i)] / priors_sum_ - act;
        pa += std::fabs(diff);
        ps += diff * diff;
    }
    abs_err_ += weight * sa / nc_;
    sqr_err_ += weight * ss / nc_;
    prior_abs_err_ += weight * pa / nc_;
    prior_sqr_err_ += weight * ps / nc_;
    matrix_[static_cast<std::size_t>(actual * nc_ + predicted)] += weight;
    (predicted == actual ? correct_ : incorrect_) += weight;
}

double Evaluation::evaluate(const Classifier& c, const Dataset& d, const std::vector<int>& rows) {
    const double before = correct_;
    std::vector<double> dist(static_cast<std::size_t>(nc_));
    std::vector<double> x(static_cast<std::size_t>(d.attribute_count()));
    for (int r : rows) {
        const double* v = d.row(static_cast<std::size_t>(r));
        x.assign(v, v + d.attribute_count());
        x[static_cast<std::size_t>(d.class_index)] = NAN;
        c.distribution(x.data(), dist.data());
        add(dist, d.class_missing(static_cast<std::size_t>(r)) ? -1 : d.class_of(static_cast<std::size_t>(r)), 1.0);
    }
    return correct_ - before;
}

double Evaluation::kappa() const {
    std::vector<double> rows(static_cast<std::size_t>(nc_)), cols(static_cast<std::size_t>(nc_));
    double sum = 0, correct = 0, chance = 0;
    for (int i = 0; i < nc_; ++i)
        for (int j = 0; j < nc_; ++j) {
            rows[static_cast<std::size_t>(i)] += confusion(i, j);
            cols[static_cast<std::size_t>(j)] += confusion(i, j);
            sum += confusion(i, j);
        }
    for (int i = 0; i < nc_; ++i) {
        chance += rows[static_cast<std::size_t>(i)] * cols[static_cast<std::size_t>(i)];
        correct += confusion(i, i);
    }
    chance /= sum * sum;
    correct /= sum;
    return chance < 1 ? (correct - chance) / (1 - chance) : 1;
}

double Evaluation::mean_absolute_error() const { return abs_err_ / (with_class_ - unclassified_); }
double Evaluation::root_mean_squared_error() const { return std::sqrt(sqr_err_ / (with_class_ - unclassified_)); }
double Evaluation::relative_absolute_error() const {
    return 100 * mean_absolute_error() / (prior_abs_err_ / with_class_);
}
double Evaluation::root_relative_squared_error() const {
    return 100 * root_mean_squared_error() / std::sqrt(prior_sqr_err_ / with_class_);
}

std::string Evaluation::summary(const std::string& title) const {
    std::string t = title + "\n";
    auto num = [](double v) { return weka_double(v, 12, 4); };
    if (with_class_ > 0) {
        t += "Correctly Classified Instances     " + num(correct_) + "     " + num(100 * correct_ / with_class_) + " %\n";
        t += "Incorrectly Classified Instances   " + num(incorrect_) + "     " + num(100 * incorrect_ / with_class_) + " %\n";
        t += "Kappa statistic                    " + num(kappa()) + "\n";
        t += "Mean absolute error                " + num(mean_absolute_error()) + "\n";
        t += "Root mean squared error            " + num(root_mean_squared_error()) + "\n";
        t += "Relative absolute error            " + num(relative_absolute_error()) + " %\n";
        t += "Root relative squared error        " + num(root_relative_squared_error()) + " %\n";
    }
    if (unclassified_ > 1e-6)
        t += "UnClassified Instances             " + num(unclassified_) + "     " + num(100 * unclassified_ / with_class_) + " %\n";
    t += "Total Number of Instances          " + num(with_class_) + "\n";
    if (missing_class_ > 0) t += "Ignored Class Unknown Instances            " + num(missing_class_) + "\n";
    return t;
}

namespace {
std::string short_id(int num, int width) {
    std::string id(static_cast<std::size_t>(std::max(width, 1)), ' ');
    for (int i = width - 1; i >= 0; --i) {
        id[static_cast<std::size_t>(i)] = static_cast<char>('a' + num % 26);
        num = num / 26 - 1;
        if (num < 0) break;
    }
    return id;
}
}  // namespace

std::string Evaluation::matrix() const {
    double maxval = 0;
    bool fractional = false;
    for (double v : matrix_) {
        double cur = v < 0 ? v * -10 : v;
        if (cur > maxval) maxval = cur;
        const double fract = cur - std::rint(cur);
        if (!fractional && std::log(fract) / std::log(10.0) >= -2) fractional = true;
    }
    const int width = 1 + std::max(static_cast<int>(std::log(maxval) / std::log(10.0) + (fractional ? 3 : 0)),
                                   static_cast<int>(std::log(static_cast<double>(nc_)) / std::log(26.0)));
    std::string t = "=== Confusion Matrix ===\n\n";
    for (int i = 0; i < nc_; ++i)
        t += fractional ? " " + short_id(i, width - 3) + "   " : " " + short_id(i, width);
    t += "   <-- classified as\n";
    for (int i = 0; i < nc_; ++i) {
        for (int j = 0; j < nc_; ++j) t += " " + weka_double(confusion(i, j), width, fractional ? 2 : 0);
        t += " | " + short_id(i, width) + " = " + names_[static_cast<std::size_t>(i)] + "\n";
    }
    return t;
}

double CrossValidation::mean_pct() const {
    double s = 0;
    for (double p : fold_pct) s += p;
    return fold_pct.empty() ? 0 : s / static_cast<double>(fold_pct.size());
}

double CrossValidation::std_pct() const {
    if (fold_pct.size() < 2) return 0;
    const double m = mean_pct();
    double s = 0;
    for (double p : fold_pct) s += (p - m) * (p - m);
    return std::sqrt(s / static_cast<double>(fold_pct.size() - 1));
}

CrossValidation cross_validate(const std::function<std::unique_ptr<Classifier>()>& make, const Dataset& d,
                               const std::vector<int>& rows, int k, long seed, const FoldProgress& progress) {
    CrossValidation cv{Evaluation(d), {}, {}};
    const std::vector<Fold> folds = cross_validation_folds(d, rows, k, seed);
    for (std::size_t f = 0; f < folds.size(); ++f) {
        cv.eval.set_priors(d, folds[f].train);
        std::unique_ptr<Classifier> c = make();
        c->train(d, folds[f].train);
        const double ok = cv.eval.evaluate(*c, d, folds[f].test);
        cv.fold_correct.push_back(ok);
        cv.fold_pct.push_back(folds[f].test.empty() ? 0 : 100 * ok / static_cast<double>(folds[f].test.size()));
        if (progress) progress(static_cast<int>(f) + 1, k);
    }
    return cv;
}

}  // namespace learn
