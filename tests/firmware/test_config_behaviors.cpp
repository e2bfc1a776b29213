// The behaviours' keys: grouped in [behaviors.<module>] sections, each read into its module's
// config struct; an old file's key under [behaviors] still read as its module's.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "firmware/config.hpp"

namespace {

bool load(const std::string& text, fw::Config& cfg, std::string& err) {
    return fw::load_config_text("test.ini", text, cfg, err);
}

TEST(ConfigBehaviors, EachModulesSectionFillsItsStruct) {
    fw::Config c;
    std::string err;
    ASSERT_TRUE(load("[behaviors.approaching_ball]\napproach_max_mm_s = 350\n"
                     "[behaviors.avoiding]\navoid_back_us = 900000\n"
                     "[behaviors.stall]\nvisual_stall_us = 0\n"
                     "[behaviors.geometry.guard]\nguard_margin_cm = 3\n"
                     "[behaviors.geometry.wall_map]\nwall_map_min_points = 5\n",
                     c, err))
        << err;
    EXPECT_EQ(c.behaviors.params.approaching_ball.approach_max_mm_s, 350.0f);
    EXPECT_EQ(c.behaviors.params.avoiding.avoid_back_us, 900000);
    EXPECT_EQ(c.behaviors.params.stall.visual_stall_us, 0);
    EXPECT_EQ(c.behaviors.params.geometry.guard.guard_margin_cm, 3.0f);
    EXPECT_EQ(c.behaviors.params.geometry.wall_map.min_points, 5);
}

TEST(ConfigBehaviors, AnOldFilesKeyInBehaviorsIsReadAsItsModulesOnce) {
    fw::Config c;
    std::string err;
    ASSERT_TRUE(load("[behaviors]\napproach_slow_cm = 120\nmax_trans_mm_s = 700\n", c, err)) << err;
    EXPECT_EQ(c.behaviors.params.approaching_ball.approach_slow_cm, 120.0f);
    EXPECT_EQ(c.behaviors.params.max_trans_mm_s, 700.0f);
    fw::Config d;
    EXPECT_FALSE(load("[behaviors]\napproach_slow_cm = 120\n[behaviors.approaching_ball]\napproach_slow_cm = 90\n", d,
                      err));
    EXPECT_NE(err.find("test.ini:4"), std::string::npos) << err;
    EXPECT_NE(err.find("[behaviors.approaching_ball] approach_slow_cm given twice"), std::string::npos) << err;
    EXPECT_FALSE(load("[behaviors.avoiding]\napproach_slow_cm = 120\n", d, err));  // not that module's key
    EXPECT_NE(err.find("unknown key"), std::string::npos) << err;
}

TEST(ConfigBehaviors, TheReferenceShowsOneSectionPerModule) {
    static char buf[1 << 17] = {};
    std::FILE* f = fmemopen(buf, sizeof buf, "w");
    fw::print_config_reference(f, fw::Config{});
    std::fclose(f);
    const std::string text = buf;
    for (const char* s : {"[behaviors]", "[behaviors.memory]", "[behaviors.finding_ball]", "[behaviors.approaching_ball]",
                          "[behaviors.finding_goal]", "[behaviors.approaching_goal]", "[behaviors.shooting]",
                          "[behaviors.avoiding]", "[behaviors.stall]", "[behaviors.geometry]",
                          "[behaviors.geometry.wall_map]", "[behaviors.geometry.guard]", "[behaviors.geometry.safety]",
                          "[behaviors.geometry.way_round]"})
        EXPECT_NE(text.find(std::string("\n") + s + "\n"), std::string::npos) << s;
    // each key under its module: the shot's speeds with shooting
    const auto sec = text.find("[behaviors.shooting]");
    EXPECT_LT(sec, text.find("short_shot_mm_s"));
    EXPECT_GT(text.find("[behaviors.avoiding]"), text.find("short_shot_mm_s"));
}

}  // namespace
