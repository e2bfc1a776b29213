// `experiments --shard K/N --results FILE` and `experiments report`: shards merged give the
// unsharded run's report byte for byte, a trial's row does not depend on the shard that ran it,
// and the GNU parallel script gives the same report.
#include <gtest/gtest.h>

#include "tests/process.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string experiments_path() { return bin_dir() + "/experiments"; }

using Ran = ProcessResult;
Ran run(const std::string& cmd) { return run_process(cmd); }

// The report part of a run's output: without its wall-clock, bench, results and merge lines.
std::string report_part(const std::string& out) {
    std::istringstream in(out);
    std::string line, kept;
    while (std::getline(in, line))
        if (line.rfind("simulated ", 0) != 0 && line.rfind("bench: ", 0) != 0 && line.rfind("results: ", 0) != 0 &&
            line.rfind("merged ", 0) != 0)
            kept += line + "\n";
    return kept;
}

std::string temp_dir() {
    char name[] = "/tmp/soccer-sweep-XXXXXX";
    return mkdtemp(name) ? name : "/tmp";
}

std::vector<std::string> lines_of(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> v;
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
}

// A small sweep that still has corner trials, avoiding and a drawn gain; the cheaper renderer.
const std::string kSweep = " --random 9 --seed 21 --gain 0.7:1.3 --render-scale 2 --no-pictures --no-progress";

TEST(SweepCli, ShardsMergedGiveTheUnshardedReportByteForByte) {
    const std::string dir = temp_dir(), exe = experiments_path();
    const Ran whole = run(exe + kSweep + " -j 2 --results " + dir + "/whole.csv");
    ASSERT_EQ(whole.status, 0) << whole.out;
    std::string files;
    for (int k = 0; k < 3; ++k) {
        const std::string f = dir + "/shard_" + std::to_string(k) + (k == 1 ? ".jsonl" : ".csv");
        const Ran s = run(exe + kSweep + " -j 1 --shard " + std::to_string(k) + "/3 --results " + f +
                          (k == 1 ? " --results-format jsonl" : ""));
        ASSERT_EQ(s.status, 0) << s.out;
        EXPECT_NE(s.out.find("run: 3 trials"), std::string::npos) << s.out;
        files += " " + f;
    }
    const Ran merged = run(exe + " report" + files);
    ASSERT_EQ(merged.status, 0) << merged.out;
    EXPECT_EQ(report_part(merged.out), report_part(whole.out));
    EXPECT_NE(merged.out.find("merged 9 rows from 3 file(s)"), std::string::npos) << merged.out;

    // Each trial's row is the same whichever process ran it.
    const std::vector<std::string> w = lines_of(dir + "/whole.csv"), s0 = lines_of(dir + "/shard_0.csv");
    ASSERT_EQ(w.size(), 10u);
    ASSERT_EQ(s0.size(), 4u);
    EXPECT_EQ(s0[0], w[0]);  // header
    EXPECT_EQ(s0[1], w[1]);  // trials 1, 4, 7
    EXPECT_EQ(s0[2], w[4]);
    EXPECT_EQ(s0[3], w[7]);
    run("rm -rf " + dir);
}

TEST(SweepCli, ReportRefusesDuplicatesAndMixedSweeps) {
    const std::string dir = temp_dir(), exe = experiments_path();
    ASSERT_EQ(run(exe + kSweep + " --shard 0/3 --results " + dir + "/a.csv").status, 0);
    ASSERT_EQ(run(exe + " --random 9 --seed 22 --render-scale 2 --no-pictures --no-progress --shard 1/3 --results " + dir +
                  "/b.csv")
                  .status,
              0);
    const Ran dup = run(exe + " report " + dir + "/a.csv " + dir + "/a.csv");
    EXPECT_EQ(dup.status, 2);
    EXPECT_NE(dup.out.find("trial 1 twice"), std::string::npos) << dup.out;
    const Ran mixed = run(exe + " report " + dir + "/a.csv " + dir + "/b.csv");
    EXPECT_EQ(mixed.status, 2);
    EXPECT_NE(mixed.out.find("mixed sweep"), std::string::npos) << mixed.out;
    const Ran partial = run(exe + " report " + dir + "/a.csv");
    EXPECT_EQ(partial.status, 0);
    EXPECT_NE(partial.out.find("3 of the sweep's 9 trials present"), std::string::npos) << partial.out;
    run("rm -rf " + dir);
}

TEST(SweepCli, BadShardAndFormatArgumentsExitTwo) {
    const std::string exe = experiments_path();
    for (const char* bad : {"3/3", "-1/3", "1/0", "1", "a/b", "1/3/4", "01/3"}) {
        const Ran r = run(exe + " --random 3 --no-pictures --shard " + bad);
        EXPECT_EQ(r.status, 2) << bad << "\n" << r.out;
        EXPECT_NE(r.out.find("--shard"), std::string::npos) << r.out;
    }
    EXPECT_EQ(run(exe + " --random 3 --no-pictures --results /tmp/x --results-format xml").status, 2);
    EXPECT_EQ(run(exe + " --random 3 --no-pictures --only 2 --shard 0/2").status, 2);
    EXPECT_EQ(run(exe + " --random 3 --no-pictures --results /nonexistent-dir/r.csv").status, 2);
    EXPECT_EQ(run(exe + " report").status, 2);
}

TEST(SweepCli, GnuParallelScriptWithFourShardsGivesTheSameReport) {
    const std::string dir = temp_dir(), exe = experiments_path();
    const Ran whole = run(exe + kSweep + " -j 2");
    ASSERT_EQ(whole.status, 0) << whole.out;
    const Ran par = run("sh tools/sweep/parallel.sh -n 4 -j 2 -d " + dir + " -b " + exe + " --" + kSweep);
    ASSERT_EQ(par.status, 0) << par.out;
    for (int k = 0; k < 4; ++k) EXPECT_EQ(access((dir + "/shard_" + std::to_string(k) + ".csv").c_str(), R_OK), 0) << k;
    EXPECT_EQ(report_part(par.out), report_part(whole.out));
    run("rm -rf " + dir);
}

TEST(SweepCli, PlotWritesThreePictures) {
    const std::string dir = temp_dir(), exe = experiments_path();
    ASSERT_EQ(run(exe + kSweep + " --results " + dir + "/r.csv").status, 0);
    const Ran p = run(exe + " plot --out " + dir + "/plots " + dir + "/r.csv");
    ASSERT_EQ(p.status, 0) << p.out;
    for (const char* f : {"conditions.png", "time_to_goal.png", "losses.png"}) {
        std::ifstream in(dir + "/plots/" + f, std::ios::binary);
        char sig[8] = {};
        in.read(sig, 8);
        EXPECT_EQ(std::string(sig + 1, 3), "PNG") << f;
    }
    run("rm -rf " + dir);
}

}  // namespace
