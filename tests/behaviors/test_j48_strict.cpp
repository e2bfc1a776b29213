// The J48 reader against hostile input: nominal values out of any branch's range routed to
// "missing" without undefined behaviour, bytes and numbers a model file cannot hold refused with
// FILE:LINE, and model paths that are not regular files refused by name.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <string>

#include "behaviors/j48.hpp"

using behaviors::J48Tree;

namespace {

// colour: nominal {red, green, blue}; size: numeric.
class ColourSchema final : public behaviors::AttributeSchema {
public:
    int attribute_count() const override { return 2; }
    int attribute_index(std::string_view n) const override { return n == "colour" ? 0 : n == "size" ? 1 : -1; }
    const char* attribute_name(int i) const override { return i == 0 ? "colour" : "size"; }
    bool is_nominal(int i) const override { return i == 0; }
    int value_index(int i, std::string_view v) const override {
        if (i != 0) return -1;
        return v == "red" ? 0 : v == "green" ? 1 : v == "blue" ? 2 : -1;
    }
};

// A schema whose value indexes do not fit a tree edge.
class HugeIndexSchema final : public behaviors::AttributeSchema {
public:
    int attribute_count() const override { return 1; }
    int attribute_index(std::string_view n) const override { return n == "k" ? 0 : -1; }
    const char* attribute_name(int) const override { return "k"; }
    bool is_nominal(int) const override { return true; }
    int value_index(int, std::string_view v) const override { return v == "a" ? 0 : v == "b" ? 40000 : -1; }
};

const char* const kColourTree =
    "J48 pruned tree\n"
    "------------------\n"
    "\n"
    "colour = red: stop (5.0)\n"
    "colour = green: go (4.0/1.0)\n"
    "colour = blue\n"
    "|   size <= 2.5: go (2.0)\n"
    "|   size > 2.5: stop (3.0)\n"
    "\n"
    "Number of Leaves  : \t4\n"
    "\n"
    "Size of the tree : \t6\n";

std::string with_line(int n, const std::string& s) {
    std::string text = kColourTree, out;
    int k = 1;
    std::size_t b = 0;
    for (std::size_t e; (e = text.find('\n', b)) != std::string::npos; b = e + 1, ++k)
        out += (k == n ? s : text.substr(b, e - b)) + "\n";
    return out;
}

std::string error_of(const std::string& text, const behaviors::AttributeSchema& schema) {
    static J48Tree t;
    std::string err;
    EXPECT_FALSE(t.parse(text, "m.j48", schema, err));
    EXPECT_TRUE(t.empty());
    return err;
}

TEST(J48Nominal, ValuesNoBranchCanHaveAreMissingNotUndefined) {
    static J48Tree t;
    std::string err;
    const ColourSchema schema;
    ASSERT_TRUE(t.parse(kColourTree, "colour.j48", schema, err)) << err;
    const double inf = std::numeric_limits<double>::infinity();
    for (double v : {0.0, 1.0}) {
        const double x[2] = {v, 1.0};
        EXPECT_GE(t.classify(x), 0) << v;
    }
    const double blue[2] = {2.0, 1.0};
    EXPECT_STREQ(t.class_label(t.classify(blue)), "go");
    // Out of int's range (the old cast was undefined here), out of an edge's, negative, not whole.
    for (double v : {1e300, -1e300, inf, -inf, 3e9, 40000.0, 32768.0, 3.0, -1.0, -0.5, 0.5, 2.0000001,
                     std::numeric_limits<double>::denorm_min(), std::nan("")}) {
        const double x[2] = {v, 1.0};
        EXPECT_EQ(t.leaf_of(x), -1) << v;
        EXPECT_EQ(t.classify(x), -1) << v;
    }
}

TEST(J48Nominal, MalformedNominalSplitsNameTheirLine) {
    const ColourSchema schema;
    EXPECT_EQ(error_of(with_line(5, "colour = red: go (4.0/1.0)"), schema),
              "m.j48:5: 'colour = red' given twice (first at line 4)");
    EXPECT_EQ(error_of(with_line(5, "colour = purple: go (4.0/1.0)"), schema),
              "m.j48:5: attribute 'colour' has no value 'purple'");
    EXPECT_EQ(error_of(with_line(5, "colour <= 1: go (4.0/1.0)"), schema),
              "m.j48:5: nominal attribute 'colour' needs '=' branches");
    const HugeIndexSchema huge;
    const std::string t = "J48 pruned tree\n---\n\nk = a: x (1.0)\nk = b: y (1.0)\n\nNumber of Leaves  : \t2\n\n"
                          "Size of the tree : \t3\n";
    EXPECT_EQ(error_of(t, huge), "m.j48:5: value 'b' has index 40000, over 32767");
}

TEST(J48Strict, BytesAModelCannotHoldAreRefusedWithLineAndColumn) {
    const ColourSchema schema;
    EXPECT_EQ(error_of(with_line(7, std::string("|   size <= 2.5: go (2.0)\0", 26)), schema),
              "m.j48:7: NUL byte 0x00 at column 26");
    EXPECT_EQ(error_of(with_line(4, "colour = red: st\x1bop (5.0)"), schema),
              "m.j48:4: control character 0x1B at column 17");
    // A NUL before the header is refused too: nothing in the file is skipped unread.
    EXPECT_EQ(error_of(std::string("note\0\n", 6) + kColourTree, schema), "m.j48:1: NUL byte 0x00 at column 5");
    // CRLF line ends are Weka's on Windows: accepted.
    std::string crlf;
    for (char c : std::string(kColourTree)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    static J48Tree t;
    std::string err;
    EXPECT_TRUE(t.parse(crlf, "crlf.j48", schema, err)) << err;
}

TEST(J48Strict, NumbersOutOfRangeAreRefused) {
    const ColourSchema schema;
    EXPECT_EQ(error_of(with_line(4, "colour = red: stop (1e300)"), schema),
              "m.j48:4: leaf weight '1e300' is not a number in [0, 1e+12]");
    EXPECT_EQ(error_of(with_line(4, "colour = red: stop (5.0/1e13)"), schema),
              "m.j48:4: leaf errors '1e13' is not a number in [0, 1e+12]");
    EXPECT_EQ(error_of(with_line(7, "|   size <= 1e999: go (2.0)"), schema), "m.j48:7: threshold '1e999' is not a number");
    EXPECT_EQ(error_of(with_line(7, "|   size <= nan: go (2.0)"), schema), "m.j48:7: threshold 'nan' is not a number");
    EXPECT_EQ(error_of(with_line(12, "Size of the tree : \t99999999999999999999"), schema),
              "m.j48:12: expected 'Size of the tree : N' with a whole number N");
}

TEST(J48Strict, ModelPathsThatAreNotRegularFilesAreRefusedByName) {
    const ColourSchema schema;
    J48Tree* t = new J48Tree;
    std::string err;
    EXPECT_FALSE(t->load("/tmp", schema, err));
    EXPECT_EQ(err, "model /tmp: is a directory, not a file");
    EXPECT_FALSE(t->load("/dev/zero", schema, err));  // would never end if read
    EXPECT_EQ(err, "model /dev/zero: is a character device, not a regular file");
    const std::string fifo = "/tmp/soccer-j48-fifo-" + std::to_string(getpid());
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_FALSE(t->load(fifo.c_str(), schema, err));
    EXPECT_EQ(err, "model " + fifo + ": is a FIFO, not a regular file");
    unlink(fifo.c_str());
    EXPECT_TRUE(t->empty());
    delete t;
}

}  // namespace
