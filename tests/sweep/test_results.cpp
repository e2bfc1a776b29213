// Result rows of `experiments --results`: exact round trips through CSV and JSON Lines, strict
// readers naming FILE:LINE, and the merge's refusals.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "tools/expt/plot.hpp"
#include "tools/expt/results.hpp"

namespace {

std::string temp_path(const char* tag) {
    char name[64];
    std::snprintf(name, sizeof name, "/tmp/soccer-results-%s-XXXXXX", tag);
    const int fd = mkstemp(name);
    if (fd >= 0) close(fd);
    return name;
}

std::string write_file(const char* tag, const std::string& text) {
    const std::string p = temp_path(tag);
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

expt::SweepId id() {
    expt::SweepId s;
    s.version = "v1-test";
    s.config_hash = "0123456789abcdef";
    s.sweep = "random=3 seed=9 gain=0.6:1.5";
    s.conditions = "conditions: gain 0.6:1.5, \"noise\" 2 (config)";
    s.trials = 3;
    return s;
}

expt::TrialRow awkward_row(int index) {
    expt::TrialRow r;
    r.id = id();
    r.index = index;
    r.ball_cell = 24;
    r.robot_cell = 7;
    r.orientation = 3;
    r.seed = 18446744073709551615ull;
    r.gain = 0.1 + 0.2;  // not representable in a short decimal
    r.read_noise_dn = 3.0000000000000004;
    r.latency_us = 123456;
    r.blur = 1;
    r.slip_sigma = 0.07000000000000001;
    r.outcome = "setup error";
    r.duration_s = 1.0 / 3.0;
    for (int b = 1; b < expt::kBehaviours; ++b) r.behaviour_s[b] = b * 1e-7 + 2.5;
    r.avoid_situations = 4;
    r.avoided = 3;
    r.ball_situations = 2;
    r.ball_avoided = 1;
    r.placed_against_wall = true;
    r.touches = 17;
    r.corner = true;
    r.regained = false;
    r.max_turn_deg = -179.99999999999997;
    r.avoid_triggers = 5;
    r.stall_escapes = 6;
    r.safe_states = 7;
    r.cycles = 2040;
    r.end_robot_x_cm = -89.5;
    r.end_robot_y_cm = 1e-300;
    r.end_ball_x_cm = 5e300;
    r.end_ball_y_cm = -0.0;
    r.error = "model \"x, y\": line 3; ok? \\ / tab\there";
    return r;
}

void expect_same(const expt::TrialRow& a, const expt::TrialRow& b) {
    EXPECT_TRUE(a.id == b.id);
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.ball_cell, b.ball_cell);
    EXPECT_EQ(a.robot_cell, b.robot_cell);
    EXPECT_EQ(a.orientation, b.orientation);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.gain, b.gain);
    EXPECT_EQ(a.read_noise_dn, b.read_noise_dn);
    EXPECT_EQ(a.latency_us, b.latency_us);
    EXPECT_EQ(a.blur, b.blur);
    EXPECT_EQ(a.slip_sigma, b.slip_sigma);
    EXPECT_EQ(a.outcome, b.outcome);
    EXPECT_EQ(a.duration_s, b.duration_s);
    for (int k = 1; k < expt::kBehaviours; ++k) EXPECT_EQ(a.behaviour_s[k], b.behaviour_s[k]) << k;
    EXPECT_EQ(a.avoid_situations, b.avoid_situations);
    EXPECT_EQ(a.avoided, b.avoided);
    EXPECT_EQ(a.ball_situations, b.ball_situations);
    EXPECT_EQ(a.ball_avoided, b.ball_avoided);
    EXPECT_EQ(a.placed_against_wall, b.placed_against_wall);
    EXPECT_EQ(a.touches, b.touches);
    EXPECT_EQ(a.corner, b.corner);
    EXPECT_EQ(a.regained, b.regained);
    EXPECT_EQ(a.max_turn_deg, b.max_turn_deg);
    EXPECT_EQ(a.avoid_triggers, b.avoid_triggers);
    EXPECT_EQ(a.stall_escapes, b.stall_escapes);
    EXPECT_EQ(a.safe_states, b.safe_states);
    EXPECT_EQ(a.cycles, b.cycles);
    EXPECT_EQ(a.end_robot_x_cm, b.end_robot_x_cm);
    EXPECT_EQ(a.end_robot_y_cm, b.end_robot_y_cm);
    EXPECT_EQ(a.end_ball_x_cm, b.end_ball_x_cm);
    EXPECT_EQ(a.end_ball_y_cm, b.end_ball_y_cm);
    EXPECT_EQ(a.error, b.error);
}

void round_trip(expt::Format fmt) {
    const std::string p = temp_path("rt");
    std::FILE* f = std::fopen(p.c_str(), "w");
    ASSERT_NE(f, nullptr);
    expt::write_header(f, fmt);
    std::vector<expt::TrialRow> rows = {awkward_row(2), awkward_row(1)};
    rows[1].outcome = "goal";
    rows[1].error.clear();
    for (const expt::TrialRow& r : rows) expt::write_row(f, fmt, r);
    std::fclose(f);
    std::vector<expt::TrialRow> back;
    std::string err;
    ASSERT_TRUE(expt::read_rows(p, back, err)) << err;
    ASSERT_EQ(back.size(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) expect_same(rows[i], back[i]);
    std::remove(p.c_str());
}

TEST(Results, CsvRoundTripIsExact) { round_trip(expt::Format::csv); }
TEST(Results, JsonLinesRoundTripIsExact) { round_trip(expt::Format::jsonl); }

// A good CSV file's header and first row, to damage.
std::vector<std::string> good_csv() {
    const std::string p = temp_path("good");
    std::FILE* f = std::fopen(p.c_str(), "w");
    expt::write_header(f, expt::Format::csv);
    expt::write_row(f, expt::Format::csv, awkward_row(1));
    std::fclose(f);
    std::ifstream in(p);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    std::remove(p.c_str());
    return lines;
}

std::string read_error(const std::string& text) {
    const std::string p = write_file("bad", text);
    std::vector<expt::TrialRow> rows;
    std::string err;
    EXPECT_FALSE(expt::read_rows(p, rows, err));
    std::remove(p.c_str());
    return err.substr(err.find(':') + 1);  // without the temporary file's name
}

TEST(Results, ReaderNamesTheLineOfEachKindOfDamage) {
    const std::vector<std::string> g = good_csv();
    ASSERT_EQ(g.size(), 2u);
    EXPECT_EQ(read_error(g[0] + "\n" + g[1] + "\n" + g[1] + ",extra\n").rfind("3: ", 0), 0u);
    std::string bad_value = g[1];
    bad_value.replace(0, 1, "x");  // trial index "x"
    EXPECT_NE(read_error(g[0] + "\n" + bad_value + "\n").find("2: column \"trial\": bad value"), std::string::npos);
    EXPECT_NE(read_error("trial,outcome\n1,goal\n").find("1: header has no column"), std::string::npos);
    EXPECT_NE(read_error(g[0] + "\n\"open quote\n").find("2: unterminated quoted field"), std::string::npos);
    EXPECT_NE(read_error(g[0] + "\n" + g[1] + "\n{\"trial\":1}\n").find("3: "), std::string::npos);
    EXPECT_NE(read_error("").find("empty file"), std::string::npos);
    EXPECT_NE(read_error(std::string(g[0] + "\n" + g[1]).insert(g[0].size() + 3, 1, '\0')).find("2: NUL byte"),
              std::string::npos);
    EXPECT_NE(read_error("{\"trial\":1,\"trial\":2}\n").find("1: key \"trial\" twice"), std::string::npos);
    EXPECT_NE(read_error("{\"trial\":1}\n").find("1: no column"), std::string::npos);
}

TEST(Results, MergeSortsByTrialAndRefusesDuplicatesAndMixtures) {
    auto file = [](std::vector<expt::TrialRow> rows) {
        const std::string p = temp_path("merge");
        std::FILE* f = std::fopen(p.c_str(), "w");
        expt::write_header(f, expt::Format::csv);
        for (const expt::TrialRow& r : rows) expt::write_row(f, expt::Format::csv, r);
        std::fclose(f);
        return p;
    };
    const std::string a = file({awkward_row(3), awkward_row(1)}), b = file({awkward_row(2)});
    std::vector<expt::TrialRow> out;
    std::string err;
    ASSERT_TRUE(expt::merge_rows({a, b}, out, err)) << err;
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].index, 1);
    EXPECT_EQ(out[1].index, 2);
    EXPECT_EQ(out[2].index, 3);

    EXPECT_FALSE(expt::merge_rows({a, a}, out, err));
    EXPECT_NE(err.find("trial 1 twice"), std::string::npos) << err;
    for (int which = 0; which < 3; ++which) {
        expt::TrialRow odd = awkward_row(2);
        (which == 0 ? odd.id.version : which == 1 ? odd.id.config_hash : odd.id.sweep) += "-other";
        const std::string c = file({odd});
        EXPECT_FALSE(expt::merge_rows({a, c}, out, err));
        EXPECT_NE(err.find(which == 0 ? "mixed build version" : which == 1 ? "mixed configuration" : "mixed sweep"),
                  std::string::npos)
            << err;
        EXPECT_NE(err.find(c), std::string::npos) << err;
        std::remove(c.c_str());
    }
    std::remove(a.c_str());
    std::remove(b.c_str());
}

TEST(Plot, WilsonIntervalMatchesTheFormula) {
    const expt::Rate none = expt::wilson(0, 10);
    EXPECT_DOUBLE_EQ(none.lo, 0.0);
    EXPECT_NEAR(none.hi, 0.2775, 5e-4);
    const expt::Rate half = expt::wilson(5, 10);
    EXPECT_NEAR(half.lo, 0.2366, 5e-4);
    EXPECT_NEAR(half.hi, 0.7634, 5e-4);
    const expt::Rate most = expt::wilson(98, 100);
    EXPECT_NEAR(most.lo, 0.9300, 5e-4);
    EXPECT_NEAR(most.hi, 0.9945, 5e-4);
}

TEST(Plot, GoalRatePerConditionBin) {
    std::vector<expt::TrialRow> rows;
    for (int i = 0; i < 40; ++i) {
        expt::TrialRow r = awkward_row(i + 1);
        r.gain = 0.6 + 0.9 * i / 39.0;
        r.outcome = i < 20 || i % 2 == 0 ? "goal" : "stuck";  // the upper half of the range loses half
        rows.push_back(r);
    }
    const std::vector<expt::Bin> bins = expt::rate_by(rows, "gain", 2);
    ASSERT_EQ(bins.size(), 2u);
    EXPECT_DOUBLE_EQ(bins[0].lo, 0.6);
    EXPECT_DOUBLE_EQ(bins[1].hi, 1.5);
    EXPECT_EQ(bins[0].rate.n, 20);
    EXPECT_EQ(bins[0].rate.k, 20);
    EXPECT_EQ(bins[1].rate.n, 20);
    EXPECT_EQ(bins[1].rate.k, 10);
    EXPECT_EQ(expt::rate_by(rows, "read_noise_dn", 6).size(), 1u);  // one value: one bin
}

}  // namespace
