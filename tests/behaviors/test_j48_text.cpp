// The J48 reader's lexical half (behaviors/j48_text.hpp) on its own: one printed tree line into
// depth, condition and leaf; the file into lines. The whole reader is tested in test_j48*.cpp.
#include <gtest/gtest.h>

#include <string>

#include "behaviors/j48_text.hpp"

namespace {

using behaviors::j48_text::Errors;
using behaviors::j48_text::Op;
using behaviors::j48_text::split_lines;
using behaviors::j48_text::split_tree_line;
using behaviors::j48_text::TreeLine;

TEST(J48Text, SplitsATreeLineIntoDepthConditionAndLeaf) {
    std::string err;
    Errors errors("t.j48", err);
    TreeLine ln;
    ASSERT_TRUE(split_tree_line("|   |   dPhi <= -0.25: 1 (12.0/2.0)", 9, ln, errors)) << err;
    EXPECT_EQ(ln.lineno, 9);
    EXPECT_EQ(ln.depth, 2);
    EXPECT_EQ(ln.attr, "dPhi");
    EXPECT_EQ(ln.op, Op::le);
    EXPECT_EQ(ln.value, "-0.25");
    EXPECT_TRUE(ln.has_leaf);
    EXPECT_FALSE(ln.root_leaf);
    EXPECT_EQ(ln.label, "1");
    EXPECT_EQ(ln.weight, 12.0);
    EXPECT_EQ(ln.errors, 2.0);

    // An inner line: no leaf. A nominal one: '='. The first operator in the line wins.
    ASSERT_TRUE(split_tree_line("outlook = sunny", 4, ln, errors)) << err;
    EXPECT_EQ(ln.depth, 0);
    EXPECT_EQ(ln.op, Op::eq);
    EXPECT_EQ(ln.value, "sunny");
    EXPECT_FALSE(ln.has_leaf);
    ASSERT_TRUE(split_tree_line("|   a > b <= c", 5, ln, errors)) << err;
    EXPECT_EQ(ln.attr, "a");
    EXPECT_EQ(ln.op, Op::gt);
    EXPECT_EQ(ln.value, "b <= c");

    // The whole tree as one leaf.
    ASSERT_TRUE(split_tree_line(": yes (14.0/5.0)", 4, ln, errors)) << err;
    EXPECT_TRUE(ln.root_leaf);
    EXPECT_EQ(ln.label, "yes");
    EXPECT_EQ(ln.weight, 14.0);
    EXPECT_TRUE(err.empty());
}

TEST(J48Text, ABadTreeLineNamesItsFileAndLine) {
    std::string err;
    Errors errors("t.j48", err);
    TreeLine ln;
    EXPECT_FALSE(split_tree_line("|  dPhi <= 1: 1 (2.0)", 7, ln, errors));
    EXPECT_EQ(err, "t.j48:7: bad indentation: each level is '|' and three spaces");
    EXPECT_FALSE(split_tree_line("dPhi <= 1: 1 (2.0/3.0)", 8, ln, errors));
    EXPECT_EQ(err, "t.j48:8: leaf errors 3 exceed its weight 2");
    EXPECT_FALSE(split_tree_line("|   : 1 (2.0)", 9, ln, errors));
    EXPECT_EQ(err, "t.j48:9: a leaf without a condition is only allowed as the whole tree");
    EXPECT_FALSE(split_tree_line("dPhi <=", 10, ln, errors));
    EXPECT_EQ(err, "t.j48:10: expected 'attribute <= value', 'attribute > value' or 'attribute = value', got 'dPhi <='");
}

TEST(J48Text, LinesLoseTheirTrailingBlanksAndCarriageReturns) {
    const auto lines = split_lines("a \r\n\tb\t\n\nc");
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(lines[0], "a");
    EXPECT_EQ(lines[1], "\tb");
    EXPECT_EQ(lines[2], "");
    EXPECT_EQ(lines[3], "c");
    EXPECT_EQ(split_lines("a\n").size(), 1u);  // a final newline ends the last line, opens none
    EXPECT_TRUE(split_lines("").empty());
}

}  // namespace
