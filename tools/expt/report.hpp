// The Table 4.3-style report of a run, computed from trial rows alone, so that `experiments`
// and `experiments report` over its shards' result files print the same bytes.
#pragma once
#include <cstdio>
#include <vector>

#include "tools/expt/results.hpp"

namespace expt {

struct Totals {
    int ran = 0, goals = 0, errors = 0;
    double total_s = 0, goal_s = 0;
    int situations = 0, avoided = 0, corners = 0, regains = 0;
    double rate() const { return ran ? 100.0 * goals / ran : 0.0; }
    double mean_goal_s() const { return goals ? goal_s / goals : 0.0; }
};
Totals totals(const std::vector<TrialRow>& rows);

// The per-trial table, the totals and shares, and the summary lines against the thesis.
void print_report(std::FILE* out, const std::vector<TrialRow>& rows);
// One line per trial that did not score, with the conditions it ran under (after the report).
void print_lost_conditions(std::FILE* out, const std::vector<TrialRow>& rows);
// The closing line: "run: N trials, G goals (P%), mean S s per goal, avoid A/S, corner R/C".
void print_run_line(std::FILE* out, const std::vector<TrialRow>& rows);

}  // namespace expt
