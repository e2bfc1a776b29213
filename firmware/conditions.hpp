// Per-trial camera and base conditions for experiment sweeps: lighting gain, read noise, frame
// latency, motion blur and wheel slip drawn uniformly from ranges, each trial from its own seed
// (so a trial's conditions depend only on its index and the sweep's seed, whatever else is run).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "firmware/config.hpp"
#include "firmware/trial.hpp"

namespace fw {

struct ConditionRange {
    double lo = -1, hi = -1;  // < 0: not given (the config's value)
    bool given() const { return lo >= 0; }
};

struct ConditionRanges {
    ConditionRange gain{1.0, 1.0};
    ConditionRange noise_dn;
    ConditionRange latency_ms;
    double blur_fraction = -1;  // share of trials with motion blur on; < 0: the config's
    ConditionRange slip_sigma;
};

// "LO:HI" or "V" (= V:V) with min <= LO <= HI; false (nothing changed) otherwise.
bool parse_condition_range(const char* text, double min, ConditionRange& out);

// The trial's conditions from ranges, drawn from the trial's own seed (spec.seed).
void draw_conditions(const ConditionRanges& r, TrialSpec& spec);

// One line for a report header: each condition's range, or the config's value.
void describe_conditions(const ConditionRanges& r, const Config& cfg, char* buf, std::size_t size);

}  // namespace fw
