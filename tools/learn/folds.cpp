// Weka's fold assignment; see folds.hpp.
#include "tools/learn/folds.hpp"

#include <utility>

namespace learn {

std::int32_t JavaRandom::next(int bits) {
    state_ = (state_ * kMul + 0xBULL) & kMask;
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(state_ >> (48 - bits)));
}

std::int32_t JavaRandom::next_int(std::int32_t bound) {
    if ((bound & -bound) == bound)
        return static_cast<std::int32_t>((static_cast<std::int64_t>(bound) * next(31)) >> 31);
    std::int32_t bits, val;
    do {
        bits = next(31);
        val = bits % bound;
    } while (static_cast<std::int64_t>(bits) - val + (bound - 1) > INT32_MAX);
    return val;
}

double JavaRandom::next_double() {
    const std::int64_t hi = next(26), lo = next(27);
    return static_cast<double>((hi << 27) + lo) * 0x1.0p-53;
}

void randomize(std::vector<int>& rows, JavaRandom& rnd) {
    for (int j = static_cast<int>(rows.size()) - 1; j > 0; --j)
        std::swap(rows[static_cast<std::size_t>(j)], rows[static_cast<std::size_t>(rnd.next_int(j + 1))]);
}

void stratify(const Dataset& d, std::vector<int>& rows, int k) {
    const std::size_t n = rows.size();
    auto same = [&](int a, int b) {
        const bool ma = d.class_missing(static_cast<std::size_t>(a)), mb = d.class_missing(static_cast<std::size_t>(b));
        if (ma || mb) return ma && mb;
        return d.class_of(static_cast<std::size_t>(a)) == d.class_of(static_cast<std::size_t>(b));
    };
    std::size_t index = 1;
    while (index < n) {
        const int first = rows[index - 1];
        for (std::size_t j = index; j < n; ++j) {
            if (same(first, rows[j])) {
                std::swap(rows[index], rows[j]);
                ++index;
            }
        }
        ++index;
    }
    std::vector<int> out;
    out.reserve(n);
    for (std::size_t start = 0; out.size() < n; ++start)
        for (std::size_t j = start; j < n; j += static_cast<std::size_t>(k)) out.push_back(rows[j]);
    rows.swap(out);
}

std::vector<Fold> cross_validation_folds(const Dataset& d, const std::vector<int>& rows_in, int k, std::int64_t seed) {
    std::vector<int> rows = rows_in;
    JavaRandom rnd(seed);
    randomize(rows, rnd);
    stratify(d, rows, k);
    const int n = static_cast<int>(rows.size());
    std::vector<Fold> folds(static_cast<std::size_t>(k));
    for (int f = 0; f < k; ++f) {
        int size = n / k, offset;
        if (f < n % k) {
            ++size;
            offset = f;
        } else {
            offset = n % k;
        }
        const int first = f * (n / k) + offset;
        Fold& fold = folds[static_cast<std::size_t>(f)];
        fold.test.assign(rows.begin() + first, rows.begin() + first + size);
        fold.train.assign(rows.begin(), rows.begin() + first);
        fold.train.insert(fold.train.end(), rows.begin() + first + size, rows.end());
        randomize(fold.train, rnd);
    }
    return folds;
}

std::vector<int> all_rows(const Dataset& d) {
    std::vector<int> r(d.rows());
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = static_cast<int>(i);
    return r;
}

}  // namespace learn
