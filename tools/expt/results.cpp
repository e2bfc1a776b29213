// Trial rows: the column table, CSV and JSON Lines writers and strict readers, the merge (the
// field syntax itself: row_codec.cpp).
#include "tools/expt/results.hpp"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>

#include "tools/expt/row_codec.hpp"

namespace expt {
using namespace codec;

namespace {

enum class Kind { integer, real, boolean, text };

// One column: its name, its JSON kind, how a row writes it and how it is read back.
struct Column {
    const char* name;
    Kind kind;
    std::function<std::string(const TrialRow&)> get;
    std::function<bool(TrialRow&, const std::string&)> set;
};

std::string real(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}
template <typename T>
std::string integer(T v) {
    return std::to_string(v);
}

bool to_i64(const std::string& s, std::int64_t& v) {
    if (s.empty()) return false;
    errno = 0;
    char* end = nullptr;
    const long long x = std::strtoll(s.c_str(), &end, 10);
    if (errno || *end) return false;
    v = x;
    return true;
}
bool to_u64(const std::string& s, std::uint64_t& v) {
    if (s.empty() || s[0] == '-') return false;
    errno = 0;
    char* end = nullptr;
    const unsigned long long x = std::strtoull(s.c_str(), &end, 10);
    if (errno || *end) return false;
    v = x;
    return true;
}
bool to_int(const std::string& s, int& v) {
    std::int64_t x;
    if (!to_i64(s, x) || x < -2147483647 || x > 2147483647) return false;
    v = static_cast<int>(x);
    return true;
}
bool to_real(const std::string& s, double& v) {
    if (s.empty()) return false;
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return *end == '\0';
}
bool to_bool(const std::string& s, bool& v) {
    if (s == "true" || s == "1") return v = true, true;
    if (s == "false" || s == "0") return v = false, true;
    return false;
}

#define COL_INT(NAME, FIELD) \
    {NAME, Kind::integer, [](const TrialRow& r) { return integer(r.FIELD); }, [](TrialRow& r, const std::string& s) { return to_int(s, r.FIELD); }}
#define COL_U64(NAME, FIELD) \
    {NAME, Kind::integer, [](const TrialRow& r) { return integer(r.FIELD); }, [](TrialRow& r, const std::string& s) { return to_u64(s, r.FIELD); }}
#define COL_REAL(NAME, FIELD) \
    {NAME, Kind::real, [](const TrialRow& r) { return real(r.FIELD); }, [](TrialRow& r, const std::string& s) { return to_real(s, r.FIELD); }}
#define COL_BOOL(NAME, FIELD) \
    {NAME, Kind::boolean, [](const TrialRow& r) { return std::string(r.FIELD ? "true" : "false"); }, \
     [](TrialRow& r, const std::string& s) { return to_bool(s, r.FIELD); }}
#define COL_TEXT(NAME, FIELD) \
    {NAME, Kind::text, [](const TrialRow& r) { return r.FIELD; }, [](TrialRow& r, const std::string& s) { r.FIELD = s; return true; }}

const std::vector<Column>& columns() {
    static const std::vector<Column> k = {
        COL_INT("trial", index),
        COL_INT("ball_cell", ball_cell),
        COL_INT("robot_cell", robot_cell),
        COL_INT("orientation", orientation),
        COL_U64("trial_seed", seed),
        COL_REAL("gain", gain),
        COL_REAL("read_noise_dn", read_noise_dn),
        {"latency_us", Kind::integer, [](const TrialRow& r) { return integer(r.latency_us); },
         [](TrialRow& r, const std::string& s) { return to_i64(s, r.latency_us); }},
        COL_INT("blur", blur),
        COL_REAL("slip_sigma", slip_sigma),
        COL_TEXT("outcome", outcome),
        COL_REAL("duration_s", duration_s),
        {"time_to_goal_s", Kind::real, [](const TrialRow& r) { return r.goal() ? real(r.duration_s) : std::string(); },
         [](TrialRow&, const std::string&) { return true; }},  // derived from outcome and duration
        COL_REAL("finding_ball_s", behaviour_s[1]),
        COL_REAL("approaching_ball_s", behaviour_s[2]),
        COL_REAL("finding_goal_s", behaviour_s[3]),
        COL_REAL("approaching_goal_s", behaviour_s[4]),
        COL_REAL("shooting_s", behaviour_s[5]),
        COL_REAL("avoiding_s", behaviour_s[6]),
        COL_INT("avoid_situations", avoid_situations),
        COL_INT("avoided", avoided),
        COL_INT("ball_situations", ball_situations),
        COL_INT("ball_avoided", ball_avoided),
        COL_BOOL("placed_against_wall", placed_against_wall),
        COL_INT("touches", touches),
        COL_BOOL("corner", corner),
        COL_BOOL("regained", regained),
        COL_REAL("max_turn_deg", max_turn_deg),
        COL_U64("avoid_triggers", avoid_triggers),
        COL_U64("stall_escapes", stall_escapes),
        COL_U64("safe_states", safe_states),
        COL_U64("cycles", cycles),
        COL_REAL("end_robot_x_cm", end_robot_x_cm),
        COL_REAL("end_robot_y_cm", end_robot_y_cm),
        COL_REAL("end_ball_x_cm", end_ball_x_cm),
        COL_REAL("end_ball_y_cm", end_ball_y_cm),
        COL_TEXT("error", error),
        COL_TEXT("version", id.version),
        COL_TEXT("config_hash", id.config_hash),
        COL_TEXT("sweep", id.sweep),
        COL_TEXT("sweep_conditions", id.conditions),
        COL_INT("sweep_trials", id.trials),
    };
    static_assert(kBehaviours == 7, "one time column per behaviour");
    return k;
}

bool fill_row(const std::vector<std::pair<std::string, std::string>>& fields, TrialRow& r, std::string& why) {
    const std::vector<Column>& cols = columns();
    for (const Column& col : cols) {
        auto it = std::find_if(fields.begin(), fields.end(), [&](const auto& f) { return f.first == col.name; });
        if (it == fields.end()) return why = std::string("no column \"") + col.name + "\"", false;
        if (!col.set(r, it->second)) return why = std::string("column \"") + col.name + "\": bad value \"" + it->second + "\"", false;
    }
    if (r.index < 1) return why = "trial index below 1", false;
    if (r.id.trials < r.index) return why = "trial index beyond sweep_trials", false;
    return true;
}

}  // namespace

TrialRow row_from_result(const fw::TrialResult& r, const fw::Config& cfg, const SweepId& id) {
    TrialRow w;
    w.id = id;
    w.index = r.spec.index;
    w.ball_cell = r.spec.triplet.ball_cell;
    w.robot_cell = r.spec.triplet.robot_cell;
    w.orientation = r.spec.triplet.orientation;
    w.seed = r.spec.seed;
    w.gain = r.spec.gain;
    w.read_noise_dn = r.spec.read_noise_dn >= 0 ? r.spec.read_noise_dn : cfg.sim.camera.read_noise_dn;
    w.latency_us = r.spec.latency_us >= 0 ? r.spec.latency_us : cfg.sim.camera.latency_us;
    w.blur = r.spec.blur >= 0 ? r.spec.blur : (cfg.sim.camera.motion_blur ? 1 : 0);
    w.slip_sigma = r.spec.slip_sigma >= 0 ? r.spec.slip_sigma : cfg.sim.world.robot.slip_sigma;
    w.outcome = fw::outcome_name(r.outcome);
    w.duration_s = r.duration_s;
    for (int b = 0; b < kBehaviours; ++b) w.behaviour_s[b] = r.behaviour_s[b];
    w.avoid_situations = r.avoid_situations;
    w.avoided = r.avoided;
    w.ball_situations = r.ball_situations;
    w.ball_avoided = r.ball_avoided;
    w.placed_against_wall = r.placed_against_wall;
    w.touches = r.touch_n + r.touches_dropped;
    w.corner = r.corner;
    w.regained = r.regained;
    w.max_turn_deg = r.max_turn_deg;
    w.avoid_triggers = r.avoid_triggers;
    w.stall_escapes = r.stall_escapes;
    w.safe_states = r.safe_states;
    w.cycles = r.cycles;
    if (r.path_n > 0) {
        const fw::PathPoint& p = r.path[r.path_n - 1];
        w.end_robot_x_cm = p.robot_x_cm;
        w.end_robot_y_cm = p.robot_y_cm;
        w.end_ball_x_cm = p.ball_x_cm;
        w.end_ball_y_cm = p.ball_y_cm;
    } else {
        w.end_robot_x_cm = r.start_robot_x_cm;
        w.end_robot_y_cm = r.start_robot_y_cm;
        w.end_ball_x_cm = r.start_ball_x_cm;
        w.end_ball_y_cm = r.start_ball_y_cm;
    }
    w.error = r.error;
    std::replace(w.error.begin(), w.error.end(), '\n', ' ');
    return w;
}

bool parse_format(const std::string& s, Format& f) {
    if (s == "csv") return f = Format::csv, true;
    if (s == "jsonl") return f = Format::jsonl, true;
    return false;
}

void write_header(std::FILE* f, Format fmt) {
    if (fmt != Format::csv) return;
    const std::vector<Column>& cols = columns();
    for (std::size_t i = 0; i < cols.size(); ++i) std::fprintf(f, "%s%s", i ? "," : "", cols[i].name);
    std::fprintf(f, "\n");
}

void write_row(std::FILE* f, Format fmt, const TrialRow& r) {
    const std::vector<Column>& cols = columns();
    std::string line;
    if (fmt == Format::csv) {
        for (std::size_t i = 0; i < cols.size(); ++i) line += (i ? "," : "") + csv_field(cols[i].get(r));
    } else {
        line = "{";
        for (std::size_t i = 0; i < cols.size(); ++i) {
            const std::string v = cols[i].get(r);
            line += (i ? "," : "") + json_string(cols[i].name) + ":";
            line += cols[i].kind == Kind::text ? json_string(v) : (v.empty() ? std::string("null") : v);
        }
        line += "}";
    }
    std::fprintf(f, "%s\n", line.c_str());
}

bool read_rows(const std::string& path, std::vector<TrialRow>& rows, std::string& error) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return error = path + ": cannot open: " + std::strerror(errno), false;
    std::string line, why;
    std::vector<std::string> header;
    int lineno = 0;
    bool json = false, first = true;
    auto fail = [&](const std::string& m) { error = path + ":" + std::to_string(lineno) + ": " + m; return false; };
    while (std::getline(in, line)) {
        ++lineno;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find('\0') != std::string::npos) return fail("NUL byte");
        if (first) {
            first = false;
            json = !line.empty() && line[0] == '{';
            if (!json) {
                if (!csv_split(line, header, why)) return fail(why);
                for (const Column& c : columns())
                    if (std::find(header.begin(), header.end(), c.name) == header.end())
                        return fail(std::string("header has no column \"") + c.name + "\" (not a results file?)");
                continue;
            }
        }
        if (line.empty()) continue;
        std::vector<std::pair<std::string, std::string>> fields;
        if (json) {
            std::map<std::string, std::string> m;
            if (!json_split(line, m, why)) return fail(why);
            fields.assign(m.begin(), m.end());
        } else {
            std::vector<std::string> v;
            if (!csv_split(line, v, why)) return fail(why);
            if (v.size() != header.size())
                return fail(std::to_string(v.size()) + " fields, the header has " + std::to_string(header.size()));
            for (std::size_t i = 0; i < v.size(); ++i) fields.emplace_back(header[i], v[i]);
        }
        TrialRow r;
        if (!fill_row(fields, r, why)) return fail(why);
        rows.push_back(r);
    }
    if (first) return error = path + ": empty file (no header)", false;
    return true;
}

bool merge_rows(const std::vector<std::string>& paths, std::vector<TrialRow>& out, std::string& error) {
    out.clear();
    std::vector<std::string> from;  // the file each row came from
    for (const std::string& p : paths) {
        std::vector<TrialRow> rows;
        if (!read_rows(p, rows, error)) return false;
        for (TrialRow& r : rows) {
            out.push_back(std::move(r));
            from.push_back(p);
        }
    }
    if (out.empty()) return error = "no trial rows in " + std::to_string(paths.size()) + " file(s)", false;
    // What must agree between rows, and how a mismatch is named.
    struct Part {
        const char* what;
        std::string (*text)(const SweepId&);
    };
    static const Part kParts[] = {
        {"build version", [](const SweepId& s) { return s.version; }},
        {"configuration", [](const SweepId& s) { return s.config_hash; }},
        {"sweep", [](const SweepId& s) { return s.sweep + "; " + s.conditions + "; " + std::to_string(s.trials) + " trials"; }},
    };
    const TrialRow& a = out.front();
    for (std::size_t i = 1; i < out.size(); ++i)
        for (const Part& p : kParts) {
            const TrialRow& b = out[i];
            if (p.text(a.id) == p.text(b.id)) continue;
            error = std::string("mixed ") + p.what + ": " + from[0] + " trial " + std::to_string(a.index) + " has \"" +
                    p.text(a.id) + "\", " + from[i] + " trial " + std::to_string(b.index) + " has \"" + p.text(b.id) + "\"";
            return false;
        }
    std::vector<std::size_t> order(out.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return out[x].index < out[y].index; });
    for (std::size_t k = 1; k < order.size(); ++k)
        if (out[order[k]].index == out[order[k - 1]].index) {
            error = "trial " + std::to_string(out[order[k]].index) + " twice: in " + from[order[k - 1]] + " and in " +
                    from[order[k]];
            return false;
        }
    std::vector<TrialRow> sorted;
    sorted.reserve(out.size());
    for (std::size_t i : order) sorted.push_back(std::move(out[i]));
    out = std::move(sorted);
    return true;
}

std::string fnv1a_hex(const std::string& text) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    char b[20];
    std::snprintf(b, sizeof b, "%016" PRIx64, h);
    return b;
}

}  // namespace expt
