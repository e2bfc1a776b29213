// The config, J48 and V4L2 fuzz targets in the ordinary test run (g++, and under ASan + UBSan in
// make check-san): every seed through its *_fuzz_one(), which aborts on a broken property, plus
// the regressions the fuzzers found. Run from the repository root (as make test does).
#include <gtest/gtest.h>

#include <dirent.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "hal/v4l2/convert.hpp"

extern "C" int ini_fuzz_one(const std::uint8_t* data, std::size_t size);
extern "C" int j48_fuzz_one(const std::uint8_t* data, std::size_t size);
extern "C" int v4l2_fuzz_one(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::string> seeds(const std::string& dir) {
    std::vector<std::string> out;
    DIR* d = opendir(dir.c_str());
    if (!d) return out;
    while (dirent* e = readdir(d)) {
        if (e->d_name[0] == '.') continue;
        std::ifstream f(dir + "/" + e->d_name, std::ios::binary);
        out.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    }
    closedir(d);
    return out;
}

using FuzzOne = int (*)(const std::uint8_t*, std::size_t);

void replay(const char* dir, FuzzOne one, std::size_t at_least) {
    const std::vector<std::string> corpus = seeds(dir);
    ASSERT_GE(corpus.size(), at_least) << dir << ": seed corpus missing (run from the repo root)";
    for (const std::string& s : corpus) {
        EXPECT_EQ(one(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()), 0);
        // Every prefix of the first 300 bytes too: truncated files are the commonest bad input.
        for (std::size_t n = 0; n < s.size() && n < 300; n += 7)
            EXPECT_EQ(one(reinterpret_cast<const std::uint8_t*>(s.data()), n), 0);
    }
}

TEST(HardenFuzzReplay, ConfigSeeds) { replay("tests/fuzz/corpus_ini", ini_fuzz_one, 4); }
TEST(HardenFuzzReplay, J48Seeds) { replay("tests/fuzz/corpus_j48", j48_fuzz_one, 3); }
TEST(HardenFuzzReplay, V4l2Seeds) { replay("tests/fuzz/corpus_v4l2", v4l2_fuzz_one, 6); }

TEST(HardenFuzzReplay, AHugeDriverWidthIsRefusedBeforeAnyArithmetic) {
    // Found by fuzz_v4l2: 715828000 * 3 bytes per row overflowed int in plan_layout.
    hal::v4l2::FrameLayout l;
    l.format = hal::v4l2::PixFmt::bgr24;
    l.width = 160 * 4473925;
    l.height = 120;
    l.bytesperline = 2000000000;
    char err[200] = {};
    EXPECT_FALSE(hal::v4l2::plan_layout(l, err, sizeof err));
    EXPECT_STREQ(err, "driver delivers 715828000x120, larger than 8192x8192");
    l.width = 160 * 51;  // 8160: the largest multiple that fits
    l.bytesperline = l.width * 3;
    EXPECT_TRUE(hal::v4l2::plan_layout(l, err, sizeof err)) << err;
}

}  // namespace
