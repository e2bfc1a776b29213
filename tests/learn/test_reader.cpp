// The ARFF and CSV readers: Weka's example files read as Weka reads them, and one FILE:LINE
// error per kind of malformed file, in the library and through the j48 tool (exit status 2).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/learn/learn_util.hpp"
#include "tools/learn/dataset.hpp"

using learn_test::load;
using learn_test::read_text;

namespace {

std::string arff_error(const std::string& text) {
    learn::Dataset d;
    std::string err;
    EXPECT_FALSE(learn::parse_arff(text, "bad.arff", d, err)) << text;
    EXPECT_EQ(d.rows(), 0u);
    return err;
}

std::string csv_error(const std::string& text) {
    learn::Dataset d;
    std::string err;
    EXPECT_FALSE(learn::parse_csv(text, "bad.csv", d, err)) << text;
    return err;
}

const char* kHead = "@relation r\n@attribute a numeric\n@attribute c {x,y}\n@data\n";

}  // namespace

TEST(ArffReader, ReadsIrisAsWekaDoes) {
    const learn::Dataset d = load("tests/data/c45/iris.arff");
    ASSERT_EQ(d.rows(), 150u);
    ASSERT_EQ(d.attribute_count(), 5);
    EXPECT_EQ(d.relation, "iris");
    EXPECT_EQ(d.class_index, 4);
    EXPECT_EQ(d.attributes[0].name, "sepallength");
    EXPECT_FALSE(d.attributes[0].nominal);
    ASSERT_EQ(d.class_count(), 3);
    EXPECT_EQ(d.class_attribute().values[2], "Iris-virginica");
    EXPECT_DOUBLE_EQ(d.at(0, 0), 5.1);
    EXPECT_EQ(d.class_of(149), 2);
}

TEST(ArffReader, MissingValuesQuotesCommentsAndCase) {
    learn::Dataset d;
    std::string err;
    const std::string text =
        "% comment\n@RELATION 'my data'\n\n@Attribute 'a b' REAL % trailing comment\n"
        "@attribute c {'x y', \"z,w\", q}\n@DATA\n% a comment row\n1.5, 'x y'\n?, \"z,w\"\n-2e3,q\n3,?\n";
    ASSERT_TRUE(learn::parse_arff(text, "t.arff", d, err)) << err;
    EXPECT_EQ(d.relation, "my data");
    EXPECT_EQ(d.attributes[0].name, "a b");
    ASSERT_EQ(d.attributes[1].values.size(), 3u);
    EXPECT_EQ(d.attributes[1].values[1], "z,w");
    ASSERT_EQ(d.rows(), 4u);
    EXPECT_TRUE(std::isnan(d.at(1, 0)));
    EXPECT_EQ(d.at(1, 1), 1);
    EXPECT_EQ(d.at(2, 0), -2000);
    EXPECT_TRUE(std::isnan(d.at(3, 1)));
}

TEST(ArffReader, WrittenArffReadsBackToTheSameValues) {
    const learn::Dataset d = load("tests/data/learn/labor.arff");
    ASSERT_GT(d.rows(), 0u);
    learn::Dataset back;
    std::string err;
    ASSERT_TRUE(learn::parse_arff(learn::to_arff(d), "back.arff", back, err)) << err;
    ASSERT_EQ(back.values.size(), d.values.size());
    for (std::size_t i = 0; i < d.values.size(); ++i)
        EXPECT_TRUE((std::isnan(d.values[i]) && std::isnan(back.values[i])) || d.values[i] == back.values[i]) << i;
}

TEST(ArffReader, OneErrorPerKindWithFileAndLine) {
    EXPECT_EQ(arff_error("@attribute a numeric\n"), "bad.arff:1: @relation expected first");
    EXPECT_EQ(arff_error("@relation r\n@attribute a text\n@data\n"), "bad.arff:2: attribute 'a': unknown type 'text'");
    EXPECT_EQ(arff_error("@relation r\n@attribute a string\n@data\n"),
              "bad.arff:2: attribute 'a': type string is not supported (numeric and nominal are)");
    EXPECT_EQ(arff_error("@relation r\n@attribute c {x,y\n@data\n"), "bad.arff:2: '}' missing at the end of the nominal values");
    EXPECT_EQ(arff_error("@relation r\n@attribute c {x,x}\n@data\n"), "bad.arff:2: nominal value 'x' declared twice");
    EXPECT_EQ(arff_error("@relation r\n@attribute a numeric\n@attribute a numeric\n@data\n"),
              "bad.arff:3: attribute 'a' declared twice");
    EXPECT_EQ(arff_error("@relation 'r\n"), "bad.arff:1: unterminated ' quote");
    EXPECT_EQ(arff_error(std::string(kHead) + "1,x\n{0 1, 1 y}\n"),
              "bad.arff:6: sparse rows ('{index value, ...}') are not supported");
    EXPECT_EQ(arff_error(std::string(kHead) + "1,x\nabc,y\n"), "bad.arff:6: attribute 'a': number expected, got 'abc'");
    EXPECT_EQ(arff_error(std::string(kHead) + "1,z\n"), "bad.arff:5: 'z' is not a declared value of 'c'");
    EXPECT_EQ(arff_error(std::string(kHead) + "1\n"), "bad.arff:5: 1 values where 2 attributes are declared");
    EXPECT_EQ(arff_error(std::string(kHead) + "1,x,y\n"), "bad.arff:5: more than 2 values");
    EXPECT_EQ(arff_error(std::string(kHead) + "1 x\n"), "bad.arff:5: ',' expected after value 1");
    EXPECT_EQ(arff_error("@relation r\n@attribute a numeric\n"), "bad.arff:2: file ends before @data");
}

TEST(CsvReader, ReadsLikeWekasCsvLoader) {
    const learn::Dataset d = load("tests/data/c45/weather.numeric.csv");
    ASSERT_EQ(d.rows(), 14u);
    EXPECT_TRUE(d.attributes[0].nominal);
    EXPECT_FALSE(d.attributes[1].nominal);
    // Nominal values in order of first appearance, as Weka's CSVLoader orders them.
    ASSERT_EQ(d.attributes[3].values.size(), 2u);
    EXPECT_EQ(d.attributes[3].values[0], "FALSE");
    EXPECT_EQ(d.class_attribute().values[0], "no");
    const learn::Dataset iris = load("tests/data/c45/iris.csv");
    const learn::Dataset iris_arff = load("tests/data/c45/iris.arff");
    ASSERT_EQ(iris.values.size(), iris_arff.values.size());
    for (std::size_t i = 0; i < iris.values.size(); ++i) EXPECT_EQ(iris.values[i], iris_arff.values[i]);
}

TEST(CsvReader, ErrorsWithFileAndLine) {
    EXPECT_EQ(csv_error(""), "bad.csv:0: empty file: a header row of attribute names is expected");
    EXPECT_EQ(csv_error("a,b\n1,2\n3\n"), "bad.csv:3: 1 fields where the header has 2");
    EXPECT_EQ(csv_error("a,b\n\"1,2\n"), "bad.csv:2: unterminated quote or text after a quoted field");
    EXPECT_EQ(csv_error("a,a\n1,2\n"), "bad.csv:1: column name 'a' appears twice");
    learn::Dataset d;
    std::string err;
    ASSERT_TRUE(learn::parse_csv("a,b\n1,2\n", "num.csv", d, err));
    EXPECT_FALSE(learn::set_class(d, "", "num.csv", err));
    EXPECT_EQ(err.rfind("num.csv:0: the class attribute 'b' is numeric", 0), 0u) << err;
    EXPECT_FALSE(learn::set_class(d, "7", "num.csv", err));
    EXPECT_EQ(err, "num.csv:0: class index '7' is not 'first', 'last' or 1..2");
}

TEST(ReaderCli, MalformedFileStopsWithFileLineAndExit2) {
    char name[] = "/tmp/learn-bad-XXXXXX.arff";
    const int fd = mkstemps(name, 5);
    ASSERT_GE(fd, 0);
    const std::string text = std::string(kHead) + "1,x\n2,nope\n";
    ASSERT_EQ(write(fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
    close(fd);
    const learn_test::Outcome o = learn_test::run(learn_test::tool("j48") + " -t " + name);
    EXPECT_EQ(o.status, 2);
    EXPECT_EQ(o.out, std::string(name) + ":6: 'nope' is not a declared value of 'c'\n");
    const learn_test::Outcome missing = learn_test::run(learn_test::tool("j48") + " -t /nonexistent.arff");
    EXPECT_EQ(missing.status, 2);
    EXPECT_EQ(missing.out, "/nonexistent.arff:0: cannot open the file\n");
    std::remove(name);
    // Weka's own refusals of option combinations, and bad values, are usage errors (exit 2).
    const learn_test::Outcome uc = learn_test::run(learn_test::tool("j48") + " -t tests/data/c45/iris.arff -U -C 0.1");
    EXPECT_EQ(uc.status, 2);
    EXPECT_NE(uc.out.find("-C makes no sense for an unpruned tree (-U)"), std::string::npos) << uc.out;
    EXPECT_EQ(learn_test::run(learn_test::tool("j48") + " -t tests/data/c45/iris.arff -M zero").status, 2);
    EXPECT_EQ(learn_test::run(learn_test::tool("j48") + " -t tests/data/c45/iris.arff -C 0.7").status, 2);
}
