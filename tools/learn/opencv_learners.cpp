// SVM and MLP of Table 4.2 from OpenCV's ml module, with Weka's default preprocessing (SMO:
// missing -> mean/mode, nominal -> binary, [0, 1]; MultilayerPerceptron: [-1, 1]); see learners.hpp.
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "tools/learn/learners.hpp"

namespace learn {

namespace {

// Numeric input matrix for OpenCV: nominal attributes as binary columns (one per value, one for
// a two-valued one), numeric ones scaled from the training range to [lo, hi], missing values
// as the training mean / mode.
class Encoder {
public:
    void fit(const Dataset& d, const std::vector<int>& rows, float lo, float hi) {
        d_ = &d;
        lo_ = lo;
        hi_ = hi;
        const int na = d.attribute_count();
        min_.assign(static_cast<std::size_t>(na), 0);
        max_.assign(static_cast<std::size_t>(na), 0);
        fill_.assign(static_cast<std::size_t>(na), 0);
        cols_ = 0;
        for (int a = 0; a < na; ++a) {
            if (a == d.class_index) continue;
            const Attribute& at = d.attributes[static_cast<std::size_t>(a)];
            std::vector<double> count(at.nominal ? at.values.size() : 0);
            double sum = 0, n = 0, mn = INFINITY, mx = -INFINITY;
            for (int r : rows) {
                const double v = d.at(static_cast<std::size_t>(r), a);
                if (is_missing(v)) continue;
                if (at.nominal) count[static_cast<std::size_t>(v)] += 1;
                sum += v;
                n += 1;
                mn = std::min(mn, v);
                mx = std::max(mx, v);
            }
            if (at.nominal) {
                std::size_t mode = 0;
                for (std::size_t i = 1; i < count.size(); ++i)
                    if (count[i] > count[mode]) mode = i;
                fill_[static_cast<std::size_t>(a)] = static_cast<double>(mode);
                cols_ += at.values.size() == 2 ? 1 : static_cast<int>(at.values.size());
            } else {
                fill_[static_cast<std::size_t>(a)] = n > 0 ? sum / n : 0;
                min_[static_cast<std::size_t>(a)] = n > 0 ? mn : 0;
                max_[static_cast<std::size_t>(a)] = n > 0 ? mx : 0;
                cols_ += 1;
            }
        }
    }
    int cols() const { return cols_; }
    void encode(const double* x, float* out) const {
        int k = 0;
        for (int a = 0; a < d_->attribute_count(); ++a) {
            if (a == d_->class_index) continue;
            const Attribute& at = d_->attributes[static_cast<std::size_t>(a)];
            const double v = is_missing(x[a]) ? fill_[static_cast<std::size_t>(a)] : x[a];
            if (at.nominal) {
                if (at.values.size() == 2) {
                    out[k++] = static_cast<float>(v);
                } else {
                    for (std::size_t i = 0; i < at.values.size(); ++i) out[k++] = static_cast<int>(v) == static_cast<int>(i) ? 1.f : 0.f;
                }
                continue;
            }
            const double range = max_[static_cast<std::size_t>(a)] - min_[static_cast<std::size_t>(a)];
            const double u = range > 0 ? (v - min_[static_cast<std::size_t>(a)]) / range : 0;
            out[k++] = static_cast<float>(lo_ + (hi_ - lo_) * u);
        }
    }
    cv::Mat matrix(const std::vector<int>& rows) const {
        cv::Mat m(static_cast<int>(rows.size()), cols_, CV_32F);
        for (std::size_t i = 0; i < rows.size(); ++i) encode(d_->row(static_cast<std::size_t>(rows[i])), m.ptr<float>(static_cast<int>(i)));
        return m;
    }

private:
    const Dataset* d_ = nullptr;
    float lo_ = 0, hi_ = 1;
    std::vector<double> min_, max_, fill_;
    int cols_ = 0;
};

std::vector<int> with_class(const Dataset& d, const std::vector<int>& rows) {
    std::vector<int> out;
    for (int r : rows)
        if (!d.class_missing(static_cast<std::size_t>(r))) out.push_back(r);
    return out;
}

class Svm final : public Classifier {
public:
    std::string name() const override { return "SVM"; }
    void train(const Dataset& d, const std::vector<int>& rows_in) override {
        const std::vector<int> rows = with_class(d, rows_in);
        nc_ = d.class_count();
        enc_.fit(d, rows, 0, 1);
        cv::Mat labels(static_cast<int>(rows.size()), 1, CV_32S);
        for (std::size_t i = 0; i < rows.size(); ++i) labels.at<int>(static_cast<int>(i)) = d.class_of(static_cast<std::size_t>(rows[i]));
        svm_ = cv::ml::SVM::create();
        svm_->setType(cv::ml::SVM::C_SVC);
        svm_->setKernel(cv::ml::SVM::LINEAR);
        svm_->setC(1);
        svm_->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100000, 1e-3));
        single_ = -1;
        int first = labels.at<int>(0);
        bool one = true;
        for (int i = 1; i < labels.rows && one; ++i) one = labels.at<int>(i) == first;
        if (one) {
            single_ = first;  // OpenCV refuses one class; the answer is that class
            return;
        }
        svm_->train(cv::ml::TrainData::create(enc_.matrix(rows), cv::ml::ROW_SAMPLE, labels));
    }
    void distribution(const double* x, double* out) const override {
        std::vector<float> in(static_cast<std::size_t>(enc_.cols()));
        enc_.encode(x, in.data());
        const int c = single_ >= 0 ? single_ : static_cast<int>(svm_->predict(cv::Mat(1, enc_.cols(), CV_32F, in.data())));
        for (int k = 0; k < nc_; ++k) out[k] = k == c ? 1 : 0;
    }

private:
    Encoder enc_;
    cv::Ptr<cv::ml::SVM> svm_;
    int nc_ = 0, single_ = -1;
};

class Mlp final : public Classifier {
public:
    std::string name() const override { return "MLP"; }
    void train(const Dataset& d, const std::vector<int>& rows_in) override {
        const std::vector<int> rows = with_class(d, rows_in);
        nc_ = d.class_count();
        enc_.fit(d, rows, -1, 1);
        const int hidden = std::max(1, (d.attribute_count() - 1 + nc_) / 2);
        cv::Mat targets(static_cast<int>(rows.size()), nc_, CV_32F, cv::Scalar(0));
        for (std::size_t i = 0; i < rows.size(); ++i) targets.at<float>(static_cast<int>(i), d.class_of(static_cast<std::size_t>(rows[i]))) = 1;
        cv::theRNG() = cv::RNG(0);  // Weka's -S 0: repeatable initial weights
        mlp_ = cv::ml::ANN_MLP::create();
        mlp_->setLayerSizes(std::vector<int>{enc_.cols(), hidden, nc_});
        mlp_->setActivationFunction(cv::ml::ANN_MLP::SIGMOID_SYM, 1, 1);
        mlp_->setTrainMethod(cv::ml::ANN_MLP::BACKPROP, 0.3, 0.2);
        // OpenCV multiplies maxCount by the number of rows itself (train_backprop): 500 epochs.
        mlp_->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, 500, 0));
        mlp_->train(cv::ml::TrainData::create(enc_.matrix(rows), cv::ml::ROW_SAMPLE, targets));
    }
    void distribution(const double* x, double* out) const override {
        std::vector<float> in(static_cast<std::size_t>(enc_.cols()));
        enc_.encode(x, in.data());
        cv::Mat res;
        mlp_->predict(cv::Mat(1, enc_.cols(), CV_32F, in.data()), res);
        double s = 0;
        for (int k = 0; k < nc_; ++k) s += out[k] = std::max(0.f, res.at<float>(0, k));
        for (int k = 0; k < nc_; ++k) out[k] = s > 0 ? out[k] / s : 1.0 / nc_;
    }

private:
    Encoder enc_;
    cv::Ptr<cv::ml::ANN_MLP> mlp_;
    int nc_ = 0;
};

}  // namespace

std::unique_ptr<Classifier> make_svm() { return std::make_unique<Svm>(); }
std::unique_ptr<Classifier> make_mlp() { return std::make_unique<Mlp>(); }

}  // namespace learn
