// The thesis's avoid tree (models/avoid-thesis.j48), loaded once for the behaviour tests (run
// from the repository root).
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"

inline const behaviors::J48Tree& thesis_tree() {
    static behaviors::J48Tree tree;
    static bool loaded = false;
    if (!loaded) {
        std::string err;
        EXPECT_TRUE(tree.load("models/avoid-thesis.j48", behaviors::line_feature_schema(), err)) << err;
        loaded = true;
    }
    return tree;
}
