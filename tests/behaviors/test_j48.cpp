// Tests of the J48 reader and routing: the thesis's Figure 4.1 tree leaf by leaf, Weka's own
// iris and weather outputs, and one FILE:LINE error per kind of malformed file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "tests/behaviors/j48_schemas.hpp"

using behaviors::J48Tree;
using j48_test::kIris;
using j48_test::WeatherSchema;

namespace {

// Tests run from the repository root (make test); the references are in tests/data (see its README).
std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    EXPECT_TRUE(in.good()) << "cannot open " << path << " (run from the repository root)";
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

const char* const kThesisModel = "models/avoid-thesis.j48";
const std::string kC45 = "tests/data/c45/";
const std::string kThesis = "tests/data/thesis-figure-4.1.txt";

int line_of(const std::string& text, const std::string& needle) {
    std::istringstream in(text);
    std::string s;
    for (int n = 1; std::getline(in, s); ++n)
        if (s == needle) return n;
    return -1;
}

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string s; std::getline(in, s);) out.push_back(s);
    return out;
}

std::string strip_indent(std::string s) {
    while (s.rfind("|   ", 0) == 0) s.erase(0, 4);
    return s;
}

// The Figure 4.1 block of the thesis text, from its header to its "Size of the tree" line.
std::string thesis_figure_text() {
    const std::vector<std::string> lines = split_lines(read_text(kThesis));
    std::string out;
    bool in = false;
    for (const std::string& s : lines) {
        if (s == "J48 pruned tree") in = true;
        if (!in) continue;
        out += s + "\n";
        if (s.rfind("Size of the tree", 0) == 0) break;
    }
    return out;
}

struct LeafCase {
    const char* leaf_line;  // the leaf's line in models/avoid-thesis.j48, indentation included
    vision::LineFeatures f;
    const char* expect_class;
};

// Feature vectors chosen by hand from the figure's thresholds, one per reachable leaf.
vision::LineFeatures feat(float sr_row2, float phi, float sr_col2) {
    vision::LineFeatures f;
    f.sr_row2 = sr_row2;
    f.phi = phi;
    f.sr_col2 = sr_col2;
    f.cont_length = 100;
    f.mean_length = 5;
    f.ic_row = 5;
    f.ic_col = 10;
    f.roundness = 0.3f;
    f.convexity = 0.9f;
    f.compactness = 2;
    return f;
}

std::vector<LeafCase> thesis_cases() {
    std::vector<LeafCase> c;
    auto add = [&](const char* line, vision::LineFeatures f, const char* cls) { c.push_back({line, f, cls}); };
    add("|   |   dsrColumn21 <= 42: 0 (2.0)", feat(20, -1, 30), "0");
    add("|   |   |   dPhi <= 2.920391: 1 (12.0)", feat(20, -1, 50), "1");
    vision::LineFeatures f = feat(20, 0, 0);
    add("|   |   |   |   dicRow <= 10: 0 (23.0/1.0)", f, "0");
    f.ic_row = 20;
    add("|   |   |   |   dicRow > 10: 1 (2.0)", f, "1");
    f.mean_length = 20;
    add("|   |   |   dMeanLength > 12.299213: 0 (242.0)", f, "0");
    f = feat(20, 0, 0);
    f.cont_length = 300;
    f.convexity = 0.5f;
    add("|   |   |   dConvexity <= 0.698842: 1 (4.0)", f, "1");
    f.convexity = 0.9f;
    add("|   |   |   |   dCompactness <= 2.466859: 1 (4.0/1.0)", f, "1");
    f.compactness = 3;
    add("|   |   |   |   dCompactness > 2.466859: 0 (10.0)", f, "0");
    f = feat(33, 0, 0);
    add("|   |   dRoundness <= 0.53691: 1 (43.0/3.0)", f, "1");
    f.roundness = 0.7f;
    f.cont_length = 200;
    add("|   |   |   |   dicColumn <= 17: 0 (2.0)", f, "0");
    f.ic_col = 30;
    add("|   |   |   |   dicColumn > 17: 1 (9.0/1.0)", f, "1");
    f.cont_length = 300;
    add("|   |   |   dContLength > 224.225403: 0 (7.0)", f, "0");
    add("|   dsrRow21 > 34: 1 (83.0/1.0)", feat(50, 0, 0), "1");
    return c;
}

J48Tree& thesis_tree() {
    static J48Tree tree;
    static bool loaded = false;
    if (!loaded) {
        std::string err;
        EXPECT_TRUE(tree.load(kThesisModel, behaviors::line_feature_schema(), err)) << err;
        loaded = true;
    }
    return tree;
}

std::string parse_error(const std::string& text, const behaviors::AttributeSchema& schema = kIris) {
    static J48Tree tree;  // 16 KB: keep it off the stack of each test
    std::string err;
    EXPECT_FALSE(tree.parse(text, "bad.j48", schema, err)) << "accepted:\n" << text;
    EXPECT_TRUE(tree.empty());
    return err;
}

const char* const kIrisTree =
    "J48 pruned tree\n"
    "------------------\n"
    "\n"
    "petalwidth <= 0.6: Iris-setosa (50.0)\n"
    "petalwidth > 0.6\n"
    "|   petalwidth <= 1.7\n"
    "|   |   petallength <= 4.9: Iris-versicolor (48.0/1.0)\n"
    "|   |   petallength > 4.9\n"
    "|   |   |   petalwidth <= 1.5: Iris-virginica (3.0)\n"
    "|   |   |   petalwidth > 1.5: Iris-versicolor (3.0/1.0)\n"
    "|   petalwidth > 1.7: Iris-virginica (46.0/1.0)\n"
    "\n"
    "Number of Leaves  : \t5\n"
    "\n"
    "Size of the tree : \t9\n";

// A comb on sepallength: "sepallength <= k: LEAF (1.0)" / "sepallength > k" nested, the last
// ">" a leaf too, with the trailer; leaf k (0-based, top to bottom) is labelled label(k). L
// leaves make 2L-1 nodes.
std::string comb_model(int leaves, const std::function<std::string(int)>& label) {
    std::string s = "J48 pruned tree\n---\n\n";
    std::string indent;
    for (int k = 0; k < leaves - 1; ++k) {
        s += indent + "sepallength <= " + std::to_string(k) + ": " + label(k) + " (1.0)\n";
        s += indent + "sepallength > " + std::to_string(k) +
             (k == leaves - 2 ? ": " + label(k + 1) + " (1.0)\n" : "\n");
        indent += "|   ";
    }
    s += "\nNumber of Leaves  : \t" + std::to_string(leaves) + "\n\nSize of the tree : \t" +
         std::to_string(2 * leaves - 1) + "\n";
    return s;
}

// kIrisTree with line n (1-based) replaced by s ("" = removed).
std::string iris_with(int n, const std::string& s, bool remove = false) {
    std::vector<std::string> lines = split_lines(kIrisTree);
    std::string out;
    for (int i = 0; i < static_cast<int>(lines.size()); ++i) {
        if (i + 1 == n) {
            if (!remove) out += s + "\n";
        } else {
            out += lines[i] + "\n";
        }
    }
    return out;
}

}  // namespace

TEST(J48ThesisTree, ParsesWithTheFiguresCounts) {
    const J48Tree& t = thesis_tree();
    ASSERT_FALSE(t.empty());
    EXPECT_EQ(t.leaf_count(), 14);
    EXPECT_EQ(t.node_count(), 27);
    EXPECT_EQ(t.class_count(), 2);
    EXPECT_GE(t.class_index("0"), 0);
    EXPECT_GE(t.class_index("1"), 0);
    // The leaf weights add up to the 446 training instances of section 4.2, and the collision
    // instances (class-1 leaves' correct weight plus class-0 leaves' errors) to 153.
    double total = 0, collisions = 0;
    for (int i = 0; i < t.node_count(); ++i) {
        const auto& n = t.node(i);
        if (n.kind != behaviors::J48NodeKind::leaf) continue;
        total += n.weight;
        collisions += std::string(t.class_label(n.cls)) == "1" ? n.weight - n.errors : n.errors;
    }
    EXPECT_DOUBLE_EQ(total, 446.0);
    EXPECT_DOUBLE_EQ(collisions, 153.0);
}

TEST(J48ThesisTree, EachReachableLeafClassifiesAsTheFigureSays) {
    const J48Tree& t = thesis_tree();
    ASSERT_FALSE(t.empty());
    const std::string model = read_text(kThesisModel);
    std::vector<bool> visited(t.node_count(), false);
    for (const LeafCase& c : thesis_cases()) {
        const int want_line = line_of(model, c.leaf_line);
        ASSERT_GT(want_line, 0) << "leaf line not in the model file: " << c.leaf_line;
        double x[behaviors::kLineAttributeCount];
        behaviors::line_feature_values(c.f, x);
        const int leaf = t.leaf_of(x);
        ASSERT_GE(leaf, 0) << c.leaf_line;
        EXPECT_EQ(t.node(leaf).line, want_line) << c.leaf_line;
        EXPECT_STREQ(t.class_label(t.classify(x)), c.expect_class) << c.leaf_line;
        visited[leaf] = true;
    }
    int leaves_visited = 0;
    for (int i = 0; i < t.node_count(); ++i)
        if (visited[i]) ++leaves_visited;
    EXPECT_EQ(leaves_visited, 13);
}

// The figure's leaf "dPhi > 2.920391: 0 (3.0/1.0)" sits under "dPhi <= -0.195257": no input
// reaches it (J48 could not have printed it; the thesis's figure is as it is).
TEST(J48ThesisTree, TheFiguresDphiLeafUnderDphiIsUnreachable) {
    const J48Tree& t = thesis_tree();
    ASSERT_FALSE(t.empty());
    const int want_line = line_of(read_text(kThesisModel), "|   |   |   dPhi > 2.920391: 0 (3.0/1.0)");
    int unreachable = 0, unreachable_line = -1;
    for (int i = 0; i < t.node_count(); ++i)
        if (!t.reachable(i)) {
            ++unreachable;
            unreachable_line = t.node(i).line;
        }
    EXPECT_EQ(unreachable, 1);
    EXPECT_EQ(unreachable_line, want_line);
    // dPhi above 2.920391 with the other values of that path lands elsewhere.
    double x[behaviors::kLineAttributeCount];
    behaviors::line_feature_values(feat(20, 3.0f, 50), x);
    EXPECT_NE(t.node(t.leaf_of(x)).line, want_line);
}

TEST(J48ThesisTree, ThresholdRoutingIsJ48s) {
    const J48Tree& t = thesis_tree();
    ASSERT_FALSE(t.empty());
    const std::string model = read_text(kThesisModel);
    const int row_le_34 = line_of(model, "|   |   dRoundness <= 0.53691: 1 (43.0/3.0)");
    const int row_gt_34 = line_of(model, "|   dsrRow21 > 34: 1 (83.0/1.0)");
    double x[behaviors::kLineAttributeCount];
    behaviors::line_feature_values(feat(34, 0, 0), x);  // exactly the threshold: "<=" branch
    EXPECT_EQ(t.node(t.leaf_of(x)).line, row_le_34);
    x[6] = 34 + 0.5e-6;  // within Weka's SMALL above: still "<="
    EXPECT_EQ(t.node(t.leaf_of(x)).line, row_le_34);
    x[6] = 34 + 2e-6;
    EXPECT_EQ(t.node(t.leaf_of(x)).line, row_gt_34);
    x[6] = NAN;  // a missing value is reported, not routed somewhere
    EXPECT_EQ(t.leaf_of(x), -1);
    EXPECT_EQ(t.classify(x), -1);
}

TEST(J48ThesisTree, ShippedFileIsTheFigureLineForLineButTheIndentation) {
    const std::vector<std::string> figure = split_lines(thesis_figure_text());
    std::vector<std::string> model = split_lines(read_text(kThesisModel));
    const int header = line_of(read_text(kThesisModel), "J48 pruned tree");
    ASSERT_GT(header, 0);
    model.erase(model.begin(), model.begin() + (header - 1));
    ASSERT_GT(figure.size(), 20u);
    ASSERT_EQ(figure.size(), model.size());
    int reindented = 0;
    for (std::size_t i = 0; i < figure.size(); ++i) {
        EXPECT_EQ(strip_indent(figure[i]), strip_indent(model[i])) << "line " << i + 1;
        if (figure[i] != model[i]) ++reindented;
    }
    // The figure prints "dPhi > -0.195257", "dMeanLength > 12.299213", "dContLength > 208.870056",
    // "dContLength > 224.225403" and "dsrRow21 > 34" one level deep, and the first's subtree
    // with it: 13 lines in all.
    EXPECT_EQ(reindented, 13);
}

TEST(J48ThesisTree, TheFiguresOwnIndentationIsRefusedWithItsLine) {
    const std::string fig = thesis_figure_text();
    J48Tree t;
    std::string err;
    EXPECT_FALSE(t.parse(fig, "figure-4.1", behaviors::line_feature_schema(), err));
    const int bad = line_of(fig, "|   |   dPhi > -0.195257");
    ASSERT_GT(bad, 0);
    EXPECT_EQ(err.rfind("figure-4.1:" + std::to_string(bad) + ": ", 0), 0u) << err;
}

TEST(J48Iris, WekasOutputFileParsesAndReproducesItsTrainingConfusionMatrix) {
    J48Tree t;
    std::string err;
    ASSERT_TRUE(t.load((kC45 + "iris.J48.txt").c_str(), kIris, err)) << err;
    EXPECT_EQ(t.leaf_count(), 5);
    EXPECT_EQ(t.node_count(), 9);
    ASSERT_EQ(t.class_count(), 3);
    // Weka's "Error on training data" confusion matrix in the same file.
    const int want[3][3] = {{50, 0, 0}, {0, 49, 1}, {0, 2, 48}};
    const char* const names[3] = {"Iris-setosa", "Iris-versicolor", "Iris-virginica"};
    int got[3][3] = {};
    std::istringstream csv(read_text(kC45 + "iris.csv"));
    std::string row;
    std::getline(csv, row);  // header
    int rows = 0;
    while (std::getline(csv, row)) {
        if (row.empty()) continue;
        double x[4];
        char label[40];
        ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%lf,%lf,%lf,%39s", &x[0], &x[1], &x[2], &x[3], label), 5);
        int actual = -1;
        for (int k = 0; k < 3; ++k)
            if (std::string(label) == names[k]) actual = k;
        ASSERT_GE(actual, 0) << row;
        const int c = t.classify(x);
        ASSERT_GE(c, 0);
        int predicted = -1;
        for (int k = 0; k < 3; ++k)
            if (std::string(t.class_label(c)) == names[k]) predicted = k;
        ++got[actual][predicted];
        ++rows;
    }
    EXPECT_EQ(rows, 150);
    for (int a = 0; a < 3; ++a)
        for (int p = 0; p < 3; ++p) EXPECT_EQ(got[a][p], want[a][p]) << names[a] << " as " << names[p];
}

TEST(J48Weather, NominalSplitsThroughTheSchemaInterface) {
    J48Tree t;
    std::string err;
    WeatherSchema schema;
    ASSERT_TRUE(t.load((kC45 + "weather.numeric.J48.txt").c_str(), schema, err)) << err;
    EXPECT_EQ(t.leaf_count(), 5);
    EXPECT_EQ(t.node_count(), 8);
    // Weka reports 14 of 14 training instances correct for this tree.
    std::istringstream csv(read_text(kC45 + "weather.numeric.csv"));
    std::string row;
    std::getline(csv, row);
    int rows = 0, correct = 0;
    while (std::getline(csv, row)) {
        if (row.empty()) continue;
        char outlook[16], windy[8], play[8];
        double temp, hum;
        ASSERT_EQ(std::sscanf(row.c_str(), "%15[^,],%lf,%lf,%7[^,],%7s", outlook, &temp, &hum, windy, play), 5);
        const double x[4] = {static_cast<double>(schema.value_index(0, outlook)), temp, hum,
                             static_cast<double>(schema.value_index(3, windy))};
        const int c = t.classify(x);
        ASSERT_GE(c, 0) << row;
        correct += std::string(t.class_label(c)) == play;
        ++rows;
    }
    EXPECT_EQ(rows, 14);
    EXPECT_EQ(correct, 14);
}

TEST(J48Parse, SingleLeafTree) {
    J48Tree t;
    std::string err;
    ASSERT_TRUE(t.parse("J48 unpruned tree\n-----\n\n: yes (14.0/5.0)\n\nNumber of Leaves  : \t1\n\n"
                        "Size of the tree : \t1\n",
                        "one.j48", kIris, err))
        << err;
    EXPECT_EQ(t.node_count(), 1);
    const double x[4] = {0, 0, 0, 0};
    EXPECT_STREQ(t.class_label(t.classify(x)), "yes");
}

TEST(J48Parse, CapacityIsExactlyKMaxNodes) {
    auto comb = [](int leaves) { return comb_model(leaves, [leaves](int k) { return k < leaves - 1 ? "a" : "b"; }); };
    static J48Tree t;
    std::string err;
    const int fit = (J48Tree::kMaxNodes + 1) / 2;
    EXPECT_TRUE(t.parse(comb(fit), "comb.j48", kIris, err)) << err;
    EXPECT_EQ(t.node_count(), J48Tree::kMaxNodes);
    err = parse_error(comb(fit + 1));
    EXPECT_NE(err.find("more than 511 nodes"), std::string::npos) << err;
    EXPECT_EQ(err.rfind("bad.j48:", 0), 0u) << err;
}

struct BadCase {
    const char* what;
    std::string text;
    int line;
    const char* message_part;
};

TEST(J48Parse, EachMalformedFileGivesItsFileAndLine) {
    const std::vector<BadCase> cases = {
        {"no header", "petalwidth <= 0.6: a (1.0)\n", 1, "header"},
        {"no dashes", iris_with(2, "=================="), 2, "dashes"},
        {"no blank after dashes", iris_with(3, "x", false), 3, "empty line"},
        {"empty tree", iris_with(4, "", false), 4, "empty"},
        {"bad indentation", iris_with(6, "|  petalwidth <= 1.7"), 6, "indentation"},
        {"tab indentation", iris_with(6, "\tpetalwidth <= 1.7"), 6, "indentation"},
        {"unknown attribute", iris_with(7, "|   |   petalarea <= 4.9: Iris-versicolor (48.0/1.0)"), 7,
         "unknown attribute 'petalarea'"},
        {"bad threshold", iris_with(7, "|   |   petallength <= 4.9x: Iris-versicolor (48.0/1.0)"), 7,
         "not a number"},
        {"threshold differs", iris_with(8, "|   |   petallength > 4.8"), 8, "expected 'petallength > 4.9'"},
        {"attribute differs", iris_with(8, "|   |   sepallength > 4.9"), 8, "branch on 'sepallength'"},
        {"'>' first", iris_with(4, "petalwidth > 0.6: Iris-setosa (50.0)"), 4, "first branch must be '<='"},
        {"no operator", iris_with(5, "petalwidth 0.6"), 5, "expected 'attribute"},
        {"leaf without counts", iris_with(4, "petalwidth <= 0.6: Iris-setosa"), 4, "class (n)"},
        {"leaf bad count", iris_with(4, "petalwidth <= 0.6: Iris-setosa (5o.0)"), 4, "weight"},
        {"errors over weight", iris_with(4, "petalwidth <= 0.6: Iris-setosa (5.0/6.0)"), 4, "exceed"},
        {"too deep", iris_with(7, "|   |   |   petallength <= 4.9: Iris-versicolor (48.0/1.0)"), 7,
         "depth 3 where depth 2 was expected"},
        {"second branch missing", iris_with(11, "", true), 11, "expected 'petalwidth > 1.7'"},
        {"third branch", iris_with(11, "|   petalwidth > 1.7: Iris-virginica (46.0/1.0)\n"
                                       "|   petalwidth > 1.7: Iris-virginica (46.0/1.0)"),
         12, "two branches"},
        {"leaf count wrong", iris_with(13, "Number of Leaves  : \t6"), 13, "says 6 but the tree has 5"},
        {"size wrong", iris_with(15, "Size of the tree : \t10"), 15, "says 10 but the tree has 9"},
        {"size not a number", iris_with(15, "Size of the tree : \tnine"), 15, "whole number"},
        {"trailer missing", iris_with(15, "", true), 14, "file ends before 'Size of the tree"},
        {"no trailer at all", std::string(kIrisTree).substr(0, std::string(kIrisTree).find("\nNumber")) + "\n", 12,
         "file ends before 'Number of Leaves"},
        {"nominal test on numeric", iris_with(4, "petalwidth = 0.6: Iris-setosa (50.0)"), 4,
         "first branch must be '<='"},
    };
    for (const BadCase& c : cases) {
        if (!c.message_part) continue;
        const std::string err = parse_error(c.text);
        const std::string prefix = "bad.j48:" + std::to_string(c.line) + ": ";
        EXPECT_EQ(err.rfind(prefix, 0), 0u) << c.what << ": " << err;
        EXPECT_NE(err.find(c.message_part), std::string::npos) << c.what << ": " << err;
    }
}

TEST(J48Parse, InternalLineWithoutSubtreeNamesTheBranch) {
    // "petalwidth > 0.6" (line 5) followed directly by the trailer: no subtree.
    std::string text = "J48 pruned tree\n---\n\npetalwidth <= 0.6: a (50.0)\npetalwidth > 0.6\n\n"
                       "Number of Leaves  : \t1\n\nSize of the tree : \t3\n";
    const std::string err = parse_error(text);
    EXPECT_EQ(err.rfind("bad.j48:6: ", 0), 0u) << err;
    EXPECT_NE(err.find("line 5 has neither a leaf nor a subtree"), std::string::npos) << err;
}

TEST(J48Parse, TooManyClassesIsAnError) {
    const std::string s = comb_model(J48Tree::kMaxClasses + 1, [](int k) { return "c" + std::to_string(k); });
    const std::string err = parse_error(s);
    EXPECT_NE(err.find("more than 8 classes"), std::string::npos) << err;
    EXPECT_EQ(err.rfind("bad.j48:", 0), 0u) << err;
}

TEST(J48Parse, UnknownNominalValueAndMissingFile) {
    WeatherSchema schema;
    std::string text = read_text(kC45 + "weather.numeric.J48.txt");
    const std::size_t at = text.find("outlook = overcast");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 18, "outlook = foggy");
    const int line = line_of(text, "outlook = foggy: yes (4.0)");
    const std::string err = parse_error(text, schema);
    EXPECT_EQ(err.rfind("bad.j48:" + std::to_string(line) + ": ", 0), 0u) << err;
    EXPECT_NE(err.find("no value 'foggy'"), std::string::npos) << err;

    J48Tree t;
    std::string e2;
    EXPECT_FALSE(t.load("models/no-such-model.j48", kIris, e2));
    EXPECT_EQ(e2, "model models/no-such-model.j48: cannot open: No such file or directory") << e2;
}
