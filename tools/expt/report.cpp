// Table 4.3, redone from trial rows.
#include "tools/expt/report.hpp"

namespace expt {

Totals totals(const std::vector<TrialRow>& rows) {
    Totals t;
    for (const TrialRow& r : rows) {
        if (r.setup_error()) {
            ++t.errors;
            continue;
        }
        ++t.ran;
        t.total_s += r.duration_s;
        if (r.goal()) {
            ++t.goals;
            t.goal_s += r.duration_s;
        }
        t.situations += r.avoid_situations;
        t.avoided += r.avoided;
        if (r.corner) {
            ++t.corners;
            if (r.regained) ++t.regains;
        }
    }
    return t;
}

void print_report(std::FILE* out, const std::vector<TrialRow>& rows) {
    if (!rows.empty()) std::fprintf(out, "%s\n", rows.front().id.conditions.c_str());
    std::fprintf(out, "%-5s %-11s %9s %9s %9s %9s %8s %8s %8s  %s\n", "trial", "config", "find_ball", "appr_ball",
                 "find_goal", "appr_goal", "shooting", "avoiding", "duration", "outcome");
    double tot[kBehaviours] = {};
    std::uint64_t tree_manoeuvres = 0, stall_manoeuvres = 0;
    int never_turned = 0;  // lost trials in which the robot never turned 10 degrees
    int ball_situations = 0, ball_avoided = 0, placed = 0;
    for (const TrialRow& r : rows) {
        if (r.setup_error()) {
            std::fprintf(out, "%-5d setup error: %s\n", r.index, r.error.c_str());
            continue;
        }
        char conf[48];
        std::snprintf(conf, sizeof conf, "(%d,%d,%d)", r.ball_cell, r.robot_cell, r.orientation);
        std::fprintf(out, "%-5d %-11s", r.index, conf);
        for (int b = 1; b < kBehaviours; ++b) {
            if (r.behaviour_s[b] > 0)
                std::fprintf(out, " %9.1f", r.behaviour_s[b]);
            else
                std::fprintf(out, " %9s", "-");
            tot[b] += r.behaviour_s[b];
        }
        std::fprintf(out, " %8.1f  %s\n", r.duration_s, r.outcome.c_str());
        if (!r.goal() && r.max_turn_deg < 10) ++never_turned;
        tree_manoeuvres += r.avoid_triggers;
        stall_manoeuvres += r.stall_escapes;
        ball_situations += r.ball_situations;
        ball_avoided += r.ball_avoided;
        placed += r.placed_against_wall ? 1 : 0;
    }
    const Totals t = totals(rows);
    std::fprintf(out, "%-17s", "totals");
    for (int b = 1; b < kBehaviours; ++b) std::fprintf(out, " %9.1f", tot[b]);
    std::fprintf(out, " %8.1f\n", t.total_s);
    std::fprintf(out, "%-17s", "share");
    for (int b = 1; b < kBehaviours; ++b) std::fprintf(out, " %8.1f%%", t.total_s > 0 ? 100.0 * tot[b] / t.total_s : 0.0);
    std::fprintf(out, "\n\n");
    std::fprintf(out, "goals %d of %d (%.1f%%), mean %.2f s per goal; thesis: 18 of 20 (90%%), 35.11 s per goal\n", t.goals,
                 t.ran, t.rate(), t.mean_goal_s());
    std::fprintf(out,
                 "avoiding situations %d, avoided %d; thesis: 10 of 12 (front within 10 cm of a wall, the ball not at the fork)\n",
                 t.situations, t.avoided);
    std::fprintf(out, "  with the ball at the fork (a ball at a wall) %d, left without touching %d; trials placed against a wall %d\n",
                 ball_situations, ball_avoided, placed);
    std::fprintf(out, "corner trials %d, ball regained %d; thesis: 4 of 5\n", t.corners, t.regains);
    std::fprintf(out, "lost trials in which the robot never turned 10 deg from its start heading: %d\n", never_turned);
    std::fprintf(out, "avoid manoeuvres: %llu started by the tree, %llu by the stall rules\n",
                 static_cast<unsigned long long>(tree_manoeuvres), static_cast<unsigned long long>(stall_manoeuvres));
}

void print_lost_conditions(std::FILE* out, const std::vector<TrialRow>& rows) {
    bool header = false;
    for (const TrialRow& r : rows) {
        if (r.goal() || r.setup_error()) continue;
        if (!header) std::fprintf(out, "lost trials' conditions: trial config outcome gain noise_dn latency_ms blur slip\n");
        header = true;
        std::fprintf(out, "lost %4d (%d,%d,%d) %-8s %5.2f %5.2f %5.0f %d %5.3f\n", r.index, r.ball_cell, r.robot_cell,
                     r.orientation, r.outcome.c_str(), r.gain, r.read_noise_dn, static_cast<double>(r.latency_us) * 1e-3,
                     r.blur, r.slip_sigma);
    }
}

void print_run_line(std::FILE* out, const std::vector<TrialRow>& rows) {
    const Totals t = totals(rows);
    std::fprintf(out, "run: %d trials, %d goals (%.0f%%), mean %.1f s per goal, avoid %d/%d, corner %d/%d\n", t.ran, t.goals,
                 t.rate(), t.mean_goal_s(), t.avoided, t.situations, t.regains, t.corners);
}

}  // namespace expt
