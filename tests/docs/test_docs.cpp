// Docs that match the code: the generated tables of docs/vision.md are rerun by
// tests/docs/vision_tables.sh with the tools of this build, and any difference fails here (the
// script prints the diff and the command that rewrites the doc). Run from the repository root.
#include <gtest/gtest.h>

#include <string>

#include "tests/process.hpp"

namespace {

TEST(Docs, VisionTablesAreWhatTheCodeProduces) {
    const ProcessResult r = run_process("BIN=" + bin_dir() + " sh tests/docs/vision_tables.sh");
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("docs/vision.md matches the code (4 tables)"), std::string::npos) << r.out;
}

}  // namespace
