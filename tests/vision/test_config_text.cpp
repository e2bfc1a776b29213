// The [vision] key applier: round trip through the writer, and clear refusals.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "vision/config_text.hpp"

namespace {

using namespace vision;

TEST(ConfigText, WrittenSectionReadsBackToTheSameConfig) {
    VisionConfig a;
    a.classifier = ClassifierKind::alife;
    a.thresholds.cls[1].lo[3] = 240;
    a.thresholds.cls[1].hi[3] = 7;
    a.thresholds.cls[1].enabled = false;  // reads back disabled although _lo / _hi enable a class
    a.min_area_px[2] = 33;
    a.alife_agents = 1234;
    char buf[4096];
    std::FILE* f = fmemopen(buf, sizeof buf, "w");
    write_vision_section(f, a);
    std::fclose(f);
    VisionConfig b;
    b.thresholds = Thresholds{};
    int keys = 0;
    for (char* line = std::strtok(buf, "\n"); line; line = std::strtok(nullptr, "\n")) {
        if (line[0] == '[' || line[0] == ';') continue;
        char* eq = std::strstr(line, " = ");
        ASSERT_NE(eq, nullptr) << line;
        *eq = '\0';
        const char* err = nullptr;
        ASSERT_TRUE(set_vision_key(b, line, eq + 3, &err)) << line << ": " << (err ? err : "");
        ++keys;
    }
    EXPECT_EQ(keys, 1 + 3 * 4 + 6);
    EXPECT_EQ(b.classifier, ClassifierKind::alife);
    EXPECT_EQ(b.min_area_px[2], 33);
    EXPECT_EQ(b.alife_agents, 1234);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(b.thresholds.cls[k].enabled, a.thresholds.cls[k].enabled);
        EXPECT_EQ(0, std::memcmp(b.thresholds.cls[k].lo, a.thresholds.cls[k].lo, 6));
        EXPECT_EQ(0, std::memcmp(b.thresholds.cls[k].hi, a.thresholds.cls[k].hi, 6));
    }
}

TEST(ConfigText, BadValuesAndKeysAreRefusedWithAMessage) {
    VisionConfig c;
    const char* err = nullptr;
    EXPECT_FALSE(set_vision_key(c, "ball_lo", "1 2 3 4 5", &err));
    EXPECT_NE(std::string(err).find("six levels"), std::string::npos);
    EXPECT_FALSE(set_vision_key(c, "ball_lo", "1 2 3 4 5 256", &err));
    EXPECT_FALSE(set_vision_key(c, "ball_lo", "1 2 3 4 5 6 7", &err));
    EXPECT_FALSE(set_vision_key(c, "classifier", "fast", &err));
    EXPECT_FALSE(set_vision_key(c, "goal_min_area_px", "-1", &err));
    EXPECT_FALSE(set_vision_key(c, "alife_agents", "2501", &err));
    EXPECT_FALSE(set_vision_key(c, "resize_factor", "2x", &err));
    EXPECT_FALSE(set_vision_key(c, "colour", "red", &err));
    EXPECT_NE(std::string(err).find("unknown"), std::string::npos);
    EXPECT_TRUE(set_vision_key(c, "ball_hi", "255,255,255,30,120,255", &err));
    EXPECT_EQ(c.thresholds.cls[0].hi[3], 30);
}

}  // namespace
