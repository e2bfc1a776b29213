// Runs experiment trials in forked worker processes on this machine. Workers take the next
// trial from a shared counter (a long trial does not hold the others up) and send each result
// back whole over their pipe; a trial's result depends on its spec alone, never on the worker.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "firmware/config.hpp"
#include "firmware/trial.hpp"

namespace expt {

// Runs every spec with up to `jobs` processes; in the worker, after_trial (if set) sees each
// result (pictures are drawn there). results[i] is specs[i]'s. A progress bar goes to stderr
// when progress is set. False, with a message, when a worker could not start or died.
bool run_pool(const fw::Config& cfg, const std::vector<fw::TrialSpec>& specs, int jobs, bool progress,
              const std::function<void(const fw::TrialResult&)>& after_trial, std::vector<fw::TrialResult>& results,
              std::string& error);

}  // namespace expt
