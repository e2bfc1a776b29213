// soccer --timing-report as an operator runs it: the table at exit, the JSON file, the flags'
// errors before anything starts.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace {

std::string soccer() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    std::string p(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    p = p.substr(0, p.rfind('/'));
    return p.substr(0, p.rfind('/')) + "/bin/soccer";
}

std::string run(const std::string& args, int& status) {
    std::string out;
    std::FILE* f = popen((soccer() + " " + args + " 2>&1").c_str(), "r");
    if (!f) return out;
    char b[4096];
    std::size_t k;
    while ((k = std::fread(b, 1, sizeof b, f)) > 0) out.append(b, k);
    const int st = pclose(f);
    status = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
    return out;
}

TEST(TimingCli, FastReportPrintsTheTableAndWritesTheJson) {
    const std::string json = testing::TempDir() + "soccer-timing.json";
    std::remove(json.c_str());
    int st = 0;
    const std::string out = run("--config config/soccer.ini --fast --cycles 40 --timing-report " + json, st);
    ASSERT_EQ(st, 0) << out;
    for (const char* s : {"timing report: 40 cycles, clock simulated", "P99.9", "ONBOARD", "WAKE", "(*) capture"})
        EXPECT_NE(out.find(s), std::string::npos) << s << "\n" << out;
    std::ifstream in(json);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_NE(ss.str().find("\"cycles\": 40,"), std::string::npos) << ss.str().substr(0, 400);
    EXPECT_NE(ss.str().find("\"load\": \"none\""), std::string::npos);
    std::remove(json.c_str());
}

TEST(TimingCli, BadLoadAndUnwritableReportAreRefused) {
    int st = 0;
    std::string out = run("--fast --cycles 3 --load disk --timing-report /tmp/x.json", st);
    EXPECT_EQ(st, 2) << out;
    EXPECT_NE(out.find("--load \"disk\": not one of cpu, io, mem"), std::string::npos) << out;
    EXPECT_EQ(out.find("STAGE"), std::string::npos) << "nothing may run";
    out = run("--config config/soccer.ini --fast --cycles 3 --timing-report /nonexistent/dir/t.json", st);
    EXPECT_EQ(st, 2) << out;
    EXPECT_NE(out.find("/nonexistent/dir/t.json: cannot write"), std::string::npos) << out;
    EXPECT_EQ(out.find("STAGE"), std::string::npos) << "refused before the run, not after it";
}

}  // namespace
