// logtool csv: one row a cycle, named columns (the stage columns named after the file header's
// cycle table), the simulated field's ground truth joined by cycle when the log has it.
#include "tools/log/log_csv.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

namespace logtool {

using namespace hal::log;

namespace {

struct Column {
    std::string name;
    std::function<void(std::FILE*, const CycleRecord&)> put;
};

void num(std::FILE* f, double v) {
    if (std::isnan(v))
        std::fputs("nan", f);
    else
        std::fprintf(f, "%.9g", v);
}
void inum(std::FILE* f, long long v) { std::fprintf(f, "%lld", v); }

std::vector<Column> object_columns(const std::string& p, LogObject CycleRecord::*m) {
    return {
        {p + "_seen", [m](std::FILE* f, const CycleRecord& c) { inum(f, (c.*m).seen); }},
        {p + "_bearing_deg", [m](std::FILE* f, const CycleRecord& c) { num(f, (c.*m).bearing_deg); }},
        {p + "_distance_cm", [m](std::FILE* f, const CycleRecord& c) { num(f, (c.*m).distance_cm); }},
        {p + "_range_ok", [m](std::FILE* f, const CycleRecord& c) { inum(f, (c.*m).range_ok); }},
        {p + "_area_px", [m](std::FILE* f, const CycleRecord& c) { inum(f, (c.*m).area_px); }},
        {p + "_cx", [m](std::FILE* f, const CycleRecord& c) { num(f, (c.*m).cx); }},
        {p + "_cy", [m](std::FILE* f, const CycleRecord& c) { num(f, (c.*m).cy); }},
        {p + "_x0", [m](std::FILE* f, const CycleRecord& c) { inum(f, (c.*m).x0); }},
        {p + "_y0", [m](std::FILE* f, const CycleRecord& c) { inum(f, (c.*m).y0); }},
        {p + "_x1", [m](std::FILE* f, const CycleRecord& c) { inum(f, (c.*m).x1); }},
        {p + "_y1", [m](std::FILE* f, const CycleRecord& c) { inum(f, (c.*m).y1); }},
    };
}

#define NUM(name, expr) Column{name, [](std::FILE* f, const CycleRecord& c) { num(f, static_cast<double>(expr)); }}
#define INT(name, expr) Column{name, [](std::FILE* f, const CycleRecord& c) { inum(f, static_cast<long long>(expr)); }}
#define TXT(name, expr) Column{name, [](std::FILE* f, const CycleRecord& c) { std::fputs(expr, f); }}

std::vector<Column> columns(const LogData& log) {
    std::vector<Column> cols = {
        INT("cycle", c.cycle),
        NUM("t_s", static_cast<double>(c.deadline_us) * 1e-6),
        INT("deadline_us", c.deadline_us),
        INT("wake_us", c.wake_us),
        INT("capture_us", c.capture_us),
        INT("frame_sequence", c.frame_sequence),
        INT("capture_status", c.capture_status),
        INT("safe_state", (c.flags & kCycSafeState) != 0),
        INT("deadline_miss", (c.flags & kCycDeadlineMiss) != 0),
        INT("frame_recorded", (c.flags & kCycFrame) != 0),
    };
    const LogFile* h = log.first_header();
    const int stages = h ? static_cast<int>(h->header.stage_count) : kMaxLogStages;
    for (int i = 0; i < stages; ++i) {
        const std::string name = h ? h->header.stages[i].name : "stage" + std::to_string(i);
        cols.push_back({"stage_" + name + "_us", [i](std::FILE* f, const CycleRecord& c) {
                            if (c.stage_us[i] == kNotRun)
                                std::fputs("", f);
                            else
                                inum(f, c.stage_us[i]);
                        }});
        cols.push_back({"stage_" + name + "_fault", [i](std::FILE* f, const CycleRecord& c) { inum(f, (c.stage_fault >> i) & 1); }});
    }
    for (const auto& o : {std::make_pair("ball", &CycleRecord::ball), std::make_pair("goal", &CycleRecord::goal),
                          std::make_pair("line", &CycleRecord::line)})
        for (Column& k : object_columns(o.first, o.second)) cols.push_back(std::move(k));
    const std::vector<Column> rest = {
        INT("line_seen", c.line_features.line_seen),
        NUM("line_roundness", c.line_features.roundness),
        NUM("line_compactness", c.line_features.compactness),
        NUM("line_convexity", c.line_features.convexity),
        NUM("line_phi", c.line_features.phi),
        NUM("line_cont_length", c.line_features.cont_length),
        NUM("line_mean_length", c.line_features.mean_length),
        NUM("line_sr_row2", c.line_features.sr_row2),
        NUM("line_sr_col2", c.line_features.sr_col2),
        NUM("line_ic_row", c.line_features.ic_row),
        NUM("line_ic_col", c.line_features.ic_col),
        NUM("line_ic_radius", c.line_features.ic_radius),
        INT("run_overflows", c.run_overflows),
        INT("region_overflows", c.region_overflows),
        TXT("mem_ball_side", side_label(c.memory.ball.side)),
        INT("mem_ball_last_seen_us", c.memory.ball.last_seen_us),
        NUM("mem_ball_bearing_deg", c.memory.ball.bearing_deg),
        TXT("mem_goal_side", side_label(c.memory.goal.side)),
        INT("mem_goal_last_seen_us", c.memory.goal.last_seen_us),
        NUM("mem_goal_bearing_deg", c.memory.goal.bearing_deg),
        INT("mem_wall_seen", c.memory.wall_seen_now),
        NUM("mem_wall_tilt_deg", c.memory.wall_tilt_deg),
        INT("mem_ball_held", c.memory.ball_held),
        TXT("winner", behaviour_label(c.arbiter.winner)),
        INT("active_mask", c.arbiter.active),
        INT("inhibited_mask", c.arbiter.inhibited),
        INT("suppressed_mask", c.arbiter.suppressed),
        INT("tree_class", c.arbiter.tree_class),
        INT("shot_long", (c.arbiter.flags & kArbShotLong) != 0),
        INT("stall_escape", (c.arbiter.flags & kArbStallEscape) != 0),
        INT("guarded", (c.arbiter.flags & kArbGuarded) != 0),
        INT("filtered", (c.arbiter.flags & kArbFiltered) != 0),
        INT("via", c.arbiter.via),
        NUM("clearance_cm", c.arbiter.clearance_cm),
        TXT("behaviour", behaviour_label(c.command.active)),
        INT("cmd_trans_mm_s", c.command.trans_mm_s),
        INT("cmd_rot_deg_s", c.command.rot_deg_s),
        INT("sent_trans_mm_s", c.command.sent_trans_mm_s),
        INT("sent_rot_deg_s", c.command.sent_rot_deg_s),
        INT("odo_t_us", c.base.t_us),
        NUM("odo_x_mm", c.base.x_mm),
        NUM("odo_y_mm", c.base.y_mm),
        NUM("odo_theta_deg", c.base.theta_rad * 180.0 / M_PI),
        INT("left_mm_s", c.base.left_mm_s),
        INT("right_mm_s", c.base.right_mm_s),
        INT("left_stall", (c.base.flags & kBaseLeftStall) != 0),
        INT("right_stall", (c.base.flags & kBaseRightStall) != 0),
        INT("motors_enabled", (c.base.flags & kBaseMotorsEnabled) != 0),
        INT("link_ok", (c.base.flags & kBaseLinkOk) != 0),
        INT("base_status", c.base.status),
        INT("front_bumpers", c.base.front_bumpers),
        NUM("battery_v", c.base.battery_v),
        INT("safe_states", c.safe_states),
        INT("deadline_misses", c.deadline_misses),
        INT("capture_faults", c.capture_faults),
        INT("bad_frames", c.bad_frames),
        INT("base_link_down", c.base_link_down),
        INT("base_faults", c.base_faults),
        INT("dropped_records", c.dropped_records),
        INT("ring_used", c.ring_used),
    };
    for (const Column& k : rest) cols.push_back(k);
    return cols;
}

}  // namespace

void write_csv(const LogData& log, std::FILE* out) {
    const std::vector<Column> cols = columns(log);
    std::map<std::uint64_t, const TruthRecord*> truth;
    for (const TruthRecord& t : log.truth) truth[t.cycle] = &t;
    const bool with_truth = !truth.empty();
    for (std::size_t i = 0; i < cols.size(); ++i) std::fprintf(out, "%s%s", i ? "," : "", cols[i].name.c_str());
    if (with_truth)
        std::fputs(",truth_robot_x_cm,truth_robot_y_cm,truth_robot_theta_deg,truth_ball_x_cm,truth_ball_y_cm,"
                   "truth_ball_held,truth_goals",
                   out);
    std::fputc('\n', out);
    for (const CycleRecord& c : log.cycles) {
        for (std::size_t i = 0; i < cols.size(); ++i) {
            if (i) std::fputc(',', out);
            cols[i].put(out, c);
        }
        if (with_truth) {
            const auto it = truth.find(c.cycle);
            if (it == truth.end()) {
                std::fputs(",,,,,,,", out);
            } else {
                const TruthRecord& t = *it->second;
                std::fprintf(out, ",%.3f,%.3f,%.3f,%.3f,%.3f,%d,%u", t.robot_x_cm, t.robot_y_cm,
                             t.robot_theta_rad * 180.0 / M_PI, t.ball_x_cm, t.ball_y_cm, t.ball_held, t.goals);
            }
        }
        std::fputc('\n', out);
    }
}

}  // namespace logtool
