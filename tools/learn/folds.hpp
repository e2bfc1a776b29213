// Weka's cross-validation folds, reproduced exactly: java.util.Random, Instances.randomize,
// Instances.stratify and trainCV/testCV, so every fold holds the rows Weka's holds.
#pragma once
#include <cstdint>
#include <vector>

#include "tools/learn/dataset.hpp"

namespace learn {

// java.util.Random (48-bit linear congruential generator).
class JavaRandom {
public:
    explicit JavaRandom(std::int64_t seed) { set_seed(seed); }
    void set_seed(std::int64_t seed) { state_ = (static_cast<std::uint64_t>(seed) ^ kMul) & kMask; }
    std::int32_t next(int bits);
    std::int32_t next_int(std::int32_t bound);  // uniform in [0, bound)
    double next_double();

private:
    static constexpr std::uint64_t kMul = 0x5DEECE66DULL;
    static constexpr std::uint64_t kMask = (1ULL << 48) - 1;
    std::uint64_t state_ = 0;
};

// Instances.randomize: for j = n-1..1 swap(j, nextInt(j+1)).
void randomize(std::vector<int>& rows, JavaRandom& rnd);
// Instances.stratify: group by class in Weka's swap order, then interleave with step k.
void stratify(const Dataset& d, std::vector<int>& rows, int k);

struct Fold {
    std::vector<int> train;  // in the order Weka trains on (trainCV with the random: shuffled)
    std::vector<int> test;   // in Weka's test order
};

// Evaluation.crossValidateModel's folds of the given rows (dataset order), seed as Weka's -s.
std::vector<Fold> cross_validation_folds(const Dataset& d, const std::vector<int>& rows, int k, std::int64_t seed);
// All rows of d in order (class-missing rows included: callers drop them as Weka's learners do).
std::vector<int> all_rows(const Dataset& d);

}  // namespace learn
