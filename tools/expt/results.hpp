// One row per experiment trial, as written by `experiments --results FILE` (CSV with a header
// row, or JSON Lines) and read back by `experiments report` / `experiments plot`. A row holds
// everything the Table 4.3 report needs, so a report merged from shard files is the report of
// the whole run; doubles are written with 17 significant digits and so read back exactly.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/trial.hpp"

namespace expt {

constexpr int kBehaviours = static_cast<int>(behaviors::Behaviour::count);

// What makes rows comparable: the same build, the same configuration and the same sweep.
struct SweepId {
    std::string version;      // the build's version (git describe at build time)
    std::string config_hash;  // FNV-1a 64 of the effective configuration's text, 16 hex digits
    std::string sweep;        // the sweep's arguments, e.g. "random=1000 seed=1 gain=1:1 ..."
    std::string conditions;   // the report's header line: each condition's range or the config's value
    int trials = 0;           // trials in the whole (unsharded) run
    bool operator==(const SweepId& o) const {
        return version == o.version && config_hash == o.config_hash && sweep == o.sweep &&
               conditions == o.conditions && trials == o.trials;
    }
};

struct TrialRow {
    SweepId id;
    int index = 0;  // 1-based trial number in the whole run
    int ball_cell = 0, robot_cell = 0, orientation = 0;
    std::uint64_t seed = 0;  // the trial's own seed
    double gain = 1.0;
    double read_noise_dn = 0;   // the camera's read noise in this trial (the config's unless drawn)
    std::int64_t latency_us = 0;  // ...and its frame latency
    int blur = 0;                 // ...motion blur on (1) or off (0)
    double slip_sigma = 0;        // ...and the wheel slip's sigma
    std::string outcome;  // fw::outcome_name
    double duration_s = 0;
    double behaviour_s[kBehaviours] = {};  // [0] (none) unused
    int avoid_situations = 0, avoided = 0, ball_situations = 0, ball_avoided = 0;
    bool placed_against_wall = false;
    int touches = 0;  // lost avoiding situations recorded plus those beyond the capacity
    bool corner = false, regained = false;
    double max_turn_deg = 0;
    std::uint64_t avoid_triggers = 0, stall_escapes = 0, safe_states = 0, cycles = 0;
    double end_robot_x_cm = 0, end_robot_y_cm = 0, end_ball_x_cm = 0, end_ball_y_cm = 0;
    std::string error;  // setup errors only

    bool goal() const { return outcome == "goal"; }
    bool setup_error() const { return outcome == fw::outcome_name(fw::Outcome::setup_error); }
};

// The row of one result; cfg gives the conditions a spec left at the configuration's values.
TrialRow row_from_result(const fw::TrialResult& r, const fw::Config& cfg, const SweepId& id);

enum class Format { csv, jsonl };
// "csv" / "jsonl"; false for anything else.
bool parse_format(const std::string& s, Format& f);

// Writes the header (CSV only) / the rows.
void write_header(std::FILE* f, Format fmt);
void write_row(std::FILE* f, Format fmt, const TrialRow& r);

// Reads every row of path, CSV or JSON Lines (told apart by the first character: '{' is JSON).
// On error returns false with "FILE:LINE: message" in error (rows read before it are kept).
bool read_rows(const std::string& path, std::vector<TrialRow>& rows, std::string& error);

// Merges the rows of several files: refuses rows of different builds, configurations or sweeps
// and a trial index seen twice, naming both files; sorts by index.
bool merge_rows(const std::vector<std::string>& paths, std::vector<TrialRow>& out, std::string& error);

// The 64-bit FNV-1a hash as 16 lower-case hex digits.
std::string fnv1a_hex(const std::string& text);

}  // namespace expt
