// Docs that match the code: the generated tables of docs/vision.md are rerun by
// tests/docs/vision_tables.sh with the tools of this build, and any difference fails here (the
// script prints the diff and the command that rewrites the doc). Run from the repository root.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

namespace {

// build/<arch>/tests/test_docs -> build/<arch>/bin
std::string bin_dir() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    std::string p(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    p = p.substr(0, p.rfind('/'));
    return p.substr(0, p.rfind('/')) + "/bin";
}

TEST(Docs, VisionTablesAreWhatTheCodeProduces) {
    const std::string cmd = "BIN=" + bin_dir() + " sh tests/docs/vision_tables.sh 2>&1";
    std::FILE* f = popen(cmd.c_str(), "r");
    ASSERT_NE(f, nullptr);
    std::string out;
    char buf[4096];
    std::size_t k;
    while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, k);
    const int st = pclose(f);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << out;
    EXPECT_NE(out.find("docs/vision.md matches the code (4 tables)"), std::string::npos) << out;
}

}  // namespace
