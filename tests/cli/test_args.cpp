// tools/cli/args: the tools' numeric arguments are read whole and in range, or refused.
#include "tools/cli/args.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "tests/process.hpp"

namespace {

TEST(ToolArgs, IntegerReadWhole) {
    long long v = -7;
    EXPECT_TRUE(cli::int_arg("t", "-n", "42", 0, 100, v));
    EXPECT_EQ(v, 42);
    EXPECT_TRUE(cli::int_arg("t", "-n", "-5", -10, 10, v));
    EXPECT_EQ(v, -5);
}

TEST(ToolArgs, IntegerRefusesJunkAndRangeLeavingOutUntouched) {
    for (const char* bad : {"", "12x", " 5", "+5", "0x10", "1e3", "3.0", "99999999999999999999", "-", "x"}) {
        long long v = 77;
        testing::internal::CaptureStderr();
        EXPECT_FALSE(cli::int_arg("tool", "--opt", bad, -1000, 1000000, v)) << bad;
        const std::string err = testing::internal::GetCapturedStderr();
        EXPECT_EQ(v, 77) << bad;
        EXPECT_NE(err.find("tool: --opt \""), std::string::npos) << err;
        EXPECT_NE(err.find("not an integer in [-1000, 1000000]"), std::string::npos) << err;
    }
    long long v = 0;
    testing::internal::CaptureStderr();
    EXPECT_FALSE(cli::int_arg("t", "-n", "101", 0, 100, v));
    EXPECT_FALSE(cli::int_arg("t", "-n", "-1", 0, 100, v));
    testing::internal::GetCapturedStderr();
    EXPECT_FALSE(cli::int_arg("t", "-n", nullptr, 0, 100, v));
}

TEST(ToolArgs, IntegerRangeClippedToTheTargetType) {
    std::uint32_t u = 0;
    EXPECT_TRUE(cli::int_arg("t", "SEED", "4294967295", 0, 9223372036854775807LL, u));
    EXPECT_EQ(u, 4294967295u);
    testing::internal::CaptureStderr();
    EXPECT_FALSE(cli::int_arg("t", "SEED", "4294967296", 0, 9223372036854775807LL, u));
    EXPECT_FALSE(cli::int_arg("t", "SEED", "-1", -5, 10, u));  // unsigned: never below 0
    std::int8_t c = 0;
    EXPECT_FALSE(cli::int_arg("t", "-c", "200", 0, 1000, c));
    testing::internal::GetCapturedStderr();
    EXPECT_TRUE(cli::int_arg("t", "-c", "127", 0, 1000, c));
    EXPECT_EQ(c, 127);
}

TEST(ToolArgs, RealReadWholeFiniteAndInRange) {
    double d = 0;
    EXPECT_TRUE(cli::real_arg("t", "--hz", "17.5", 0, 1000, d));
    EXPECT_DOUBLE_EQ(d, 17.5);
    EXPECT_TRUE(cli::real_arg("t", "--hz", "1e2", 0, 1000, d));
    EXPECT_DOUBLE_EQ(d, 100);
    for (const char* bad : {"", "nan", "inf", "-inf", "1e999", "2.5x", " 1", "1001", "-0.5"}) {
        double v = 3;
        testing::internal::CaptureStderr();
        EXPECT_FALSE(cli::real_arg("tool", "--hz", bad, 0, 1000, v)) << bad;
        const std::string err = testing::internal::GetCapturedStderr();
        EXPECT_EQ(v, 3) << bad;
        EXPECT_NE(err.find("not a number in [0, 1000]"), std::string::npos) << err;
    }
}

// Each tool that takes a count or a number refuses a malformed one with exit 2 and the message
// naming its option, before it opens anything.
TEST(ToolArgs, ToolsExitTwoOnMalformedNumbers) {
    const std::string bin = bin_dir();
    const struct {
        const char* cmd;
        const char* says;
    } cases[] = {
        {"/grab -s sim -o /nonexistent/x -n 12x", "grab: -n \"12x\""},
        {"/perceive in.png out.png --frames 0", "perceive: --frames \"0\""},
        {"/vision_synth --accuracy 5x 1", "vision_synth: COUNT \"5x\""},
        {"/vision_accuracy 1 99999999999 3", "vision_accuracy: FRAMES"},
        {"/v4l2_probe --device /nonexistent --hz nan", "v4l2_probe: --hz \"nan\""},
        {"/viewer --headless --cycles 1e3", "viewer: --cycles \"1e3\""},
        {"/sim_v4l2 --feed x --only 21", "sim_v4l2: --only \"21\""},
        {"/snapshot --seed -1", "snapshot: --seed \"-1\""},
        {"/calibrate out.ini in.png lab.png --tail 0.3", "calibrate: --tail \"0.3\""},
        {"/calibrate out.ini in.png lab.png --margin 6x", "calibrate: --margin \"6x\""},
    };
    for (const auto& c : cases) {
        const ProcessResult r = run_process(bin + c.cmd);
        EXPECT_EQ(r.status, 2) << c.cmd << "\n" << r.out;
        EXPECT_NE(r.out.find(c.says), std::string::npos) << c.cmd << "\n" << r.out;
    }
}

}  // namespace
