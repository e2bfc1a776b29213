// `make install` as a user meets it: into a DESTDIR, then the installed binary started from
// another directory finds its config's model (paths relative to the config file); the systemd
// unit and udev rule are there with what the robot needs; systemd-analyze accepts the unit.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

// build/<arch>[-san]/tests/test_cli: the make variables that select this build.
std::string make_vars() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    const std::string p(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    return p.find("-san/tests/") != std::string::npos ? "SAN=1" : "";
}

std::string sh(const std::string& cmd, int& status) {
    std::string out;
    std::FILE* f = popen((cmd + " 2>&1").c_str(), "r");
    if (!f) return out;
    char b[4096];
    std::size_t k;
    while ((k = std::fread(b, 1, sizeof b, f)) > 0) out.append(b, k);
    const int st = pclose(f);
    status = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
    return out;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

bool executable(const std::string& p) { return access(p.c_str(), X_OK) == 0; }

TEST(Install, IntoDestdirAndStartedFromAnotherDirectory) {
    const std::string dest = testing::TempDir() + "soccer-destdir";
    int st = 0;
    sh("rm -rf " + dest, st);
    const std::string out = sh("make --no-print-directory -s install " + make_vars() + " PREFIX=/usr DESTDIR=" + dest, st);
    ASSERT_EQ(st, 0) << out;
    const std::string root = dest + "/usr";
    ASSERT_TRUE(executable(root + "/bin/soccer"));
    for (const char* f : {"/share/soccer/config/soccer.ini", "/share/soccer/config/robot.ini",
                          "/share/soccer/models/avoid-thesis.j48", "/share/soccer/models/avoid-sim.j48",
                          "/lib/systemd/system/soccer.service"})
        EXPECT_EQ(access((root + f).c_str(), R_OK), 0) << f;
    const std::string rules = slurp(dest + "/etc/udev/rules.d/99-soccer.rules");
    EXPECT_NE(rules.find("SYMLINK+=\"pioneer\""), std::string::npos);
    EXPECT_NE(rules.find("SYMLINK+=\"robotcam\""), std::string::npos);
    const std::string unit = slurp(root + "/lib/systemd/system/soccer.service");
    for (const char* s : {"ExecStart=/usr/bin/soccer --config /usr/share/soccer/config/robot.ini", "Restart=on-failure",
                          "DynamicUser=yes", "SupplementaryGroups=dialout video", "LimitRTPRIO=", "LimitMEMLOCK=infinity",
                          "PrivateNetwork=yes"})
        EXPECT_NE(unit.find(s), std::string::npos) << s << "\n" << unit;

    // From / : the shipped config's model path is relative to the config, not to the cwd.
    const std::string run = sh("cd / && " + root + "/bin/soccer --config " + root +
                                   "/share/soccer/config/soccer.ini --cycles 20",
                               st);
    EXPECT_EQ(st, 0) << run;
    EXPECT_NE(run.find("simulated field:"), std::string::npos) << run;
    // The robot config reads (its devices are not here, so only --print-config) and names the
    // installed thesis tree.
    const std::string cfg = sh("cd / && " + root + "/bin/soccer --config " + root +
                                   "/share/soccer/config/robot.ini --print-config",
                               st);
    EXPECT_EQ(st, 0) << cfg;
    EXPECT_NE(cfg.find("avoid_model = " + root + "/share/soccer/config/../models/avoid-thesis.j48"), std::string::npos)
        << cfg.substr(0, 400);
    sh("rm -rf " + dest, st);
}

TEST(Install, SystemdAcceptsTheUnit) {
    int st = 0;
    sh("command -v systemd-analyze", st);
    if (st != 0) GTEST_SKIP() << "systemd-analyze not installed";
    const std::string prefix = testing::TempDir() + "soccer-prefix";
    sh("rm -rf " + prefix, st);
    const std::string out = sh("make --no-print-directory -s install " + make_vars() + " PREFIX=" + prefix +
                                   " UDEV_RULES_DIR=" + prefix + "/etc/udev/rules.d",
                               st);
    ASSERT_EQ(st, 0) << out;
    const std::string v = sh("systemd-analyze verify " + prefix + "/lib/systemd/system/soccer.service", st);
    EXPECT_EQ(st, 0) << v;
    EXPECT_EQ(v, "") << v;
    sh("rm -rf " + prefix, st);
}

}  // namespace
