// `experiments plot [--out DIR] [--config FILE] FILE...`: PNG summaries of result files, so a
// study can be looked at rather than read: goal rate with a 95% interval per condition bin,
// the time-to-goal distribution, and where on the field the lost trials ended.
#pragma once
#include <string>
#include <vector>

#include "tools/expt/results.hpp"

namespace expt {

// A goal rate with its 95% Wilson score interval.
struct Rate {
    int n = 0, k = 0;
    double p = 0, lo = 0, hi = 0;
};
Rate wilson(int k, int n);

// Goal rate per bin of one condition column ("gain", "read_noise_dn", "latency_us"): up to
// `bins` equal-width bins over the values present; one bin when the value does not vary.
struct Bin {
    double lo = 0, hi = 0;
    Rate rate;
};
std::vector<Bin> rate_by(const std::vector<TrialRow>& rows, const std::string& column, int bins);

// argv[0] is "plot". Returns the exit status.
int plot_main(int argc, char** argv);

}  // namespace expt
