// J48 against Weka 3.6's own output: the whole `J48 -t FILE` text (tree byte for byte, training
// and cross-validation summaries, kappa, error measures, confusion matrices) on iris and weather
// (tests/data/c45), on Weka's labor, soybean, vote and segment data with -U, -S, -C, -M and on its
// breast-cancer and credit-g data (tests/data/learn, see its README); Weka's exact fold assignment
// and per-fold counts.
#include <gtest/gtest.h>

#include <sstream>

#include "tests/learn/learn_util.hpp"
#include "tools/learn/c45.hpp"
#include "tools/learn/folds.hpp"
#include "tools/learn/j48_run.hpp"

using learn_test::load;
using learn_test::read_text;
using learn_test::without_clock;

namespace {

std::string ours(const std::string& file, const learn::J48RunOptions& o) {
    const learn::Dataset d = load(file);
    EXPECT_GT(d.rows(), 0u) << file;
    return learn::weka_report(learn::run_j48(d, o), o);
}

learn::J48RunOptions opts(const std::string& typed) {
    learn::J48RunOptions o;
    o.typed_options = typed.empty() ? "" : typed + " ";
    std::istringstream in(typed);
    for (std::string a; in >> a;) {
        if (a == "-U") o.tree.unpruned = true;
        if (a == "-S") o.tree.subtree_raising = false;
        if (a == "-C") { std::string v; in >> v; o.tree.confidence = std::stof(v); }
        if (a == "-M") { std::string v; in >> v; o.tree.min_instances = std::stoi(v); }
    }
    return o;
}

// The tree section only: from the header to "Size of the tree".
std::string tree_section(const std::string& text) {
    const std::size_t a = text.find("J48 ");
    const std::size_t b = text.find('\n', text.find("Size of the tree"));
    return text.substr(a, b + 1 - a);
}

void expect_weka(const std::string& data, const std::string& weka_out, const std::string& typed) {
    const std::string want = read_text(weka_out);
    ASSERT_FALSE(want.empty()) << weka_out;
    const std::string got = ours(data, opts(typed));
    EXPECT_EQ(tree_section(got), tree_section(want)) << data << " " << typed;
    EXPECT_EQ(without_clock(got), without_clock(want)) << data << " " << typed;
}

}  // namespace

TEST(J48Weka, IrisWholeOutputIdentical) {
    expect_weka("tests/data/c45/iris.arff", "tests/data/c45/iris.J48.txt", "-C 0.25 -M 2");
}

TEST(J48Weka, WeatherNumericWholeOutputIdentical) {
    expect_weka("tests/data/c45/weather.numeric.arff", "tests/data/c45/weather.numeric.J48.txt", "-C 0.25 -M 2");
}

TEST(J48Weka, MissingValuesNominalAndNumericLabor) {
    // labor: 57 rows, 16 attributes, a third of the values missing (fractional leaf counts).
    const std::string want = read_text("tests/data/learn/labor.J48.txt");
    EXPECT_NE(want.find("(15.27/2.27)"), std::string::npos);  // fractional weights are printed
    expect_weka("tests/data/learn/labor.arff", "tests/data/learn/labor.J48.txt", "");
    expect_weka("tests/data/learn/labor.arff", "tests/data/learn/labor-C0.1-M5.J48.txt", "-C 0.1 -M 5");
}

TEST(J48Weka, UnprunedTree) {
    expect_weka("tests/data/learn/labor.arff", "tests/data/learn/labor-U.J48.txt", "-U");
    expect_weka("tests/data/learn/soybean.arff", "tests/data/learn/soybean-U.J48.txt", "-U");
}

TEST(J48Weka, SubtreeRaisingChangesTheTreeAsInWeka) {
    // On these files raising a subtree gives a different tree from -S (no raising): both match.
    for (const char* f : {"labor", "soybean"}) {
        const std::string base = std::string("tests/data/learn/") + f;
        EXPECT_NE(tree_section(read_text(base + ".J48.txt")), tree_section(read_text(base + "-S.J48.txt"))) << f;
        expect_weka(base + ".arff", base + ".J48.txt", "");
        expect_weka(base + ".arff", base + "-S.J48.txt", "-S");
    }
}

TEST(J48Weka, NominalManyValuesAndTheLargestFile) {
    expect_weka("tests/data/learn/vote.arff", "tests/data/learn/vote.J48.txt", "");
    expect_weka("tests/data/learn/vote.arff", "tests/data/learn/vote-S.J48.txt", "-S");
    expect_weka("tests/data/learn/segment-challenge.arff", "tests/data/learn/segment-challenge.J48.txt", "");
}

// Missing nominal values split into fractional weights at training (breast-cancer), and a
// larger mixed file (credit-g: 1,000 rows, 13 nominal and 7 numeric attributes).
TEST(J48Weka, BreastCancerAndCreditG) {
    expect_weka("tests/data/learn/breast-cancer.arff", "tests/data/learn/breast-cancer.J48.txt", "");
    expect_weka("tests/data/learn/credit-g.arff", "tests/data/learn/credit-g.J48.txt", "");
}

TEST(WekaFolds, IrisFoldAssignmentAndPerFoldCountsAsWeka) {
    const learn::Dataset d = load("tests/data/c45/iris.arff");
    std::istringstream in(read_text("tests/data/c45/iris.folds10.seed1.txt"));
    std::string line;
    std::vector<int> order, fold_of(150, -1), fold_correct;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string a, b;
        ls >> a >> b;
        if (b == "order_after_randomize_and_stratify")
            for (int v; ls >> v;) order.push_back(v);
        if (b == "fold") {
            int f, size, correct;
            std::string t1, t2;
            ls >> f >> t1 >> size >> t2 >> correct;
            fold_correct.push_back(correct);
        }
        const std::size_t comma = line.find(',');
        if (comma != std::string::npos && line[0] != 'r')
            fold_of[static_cast<std::size_t>(std::stoi(line.substr(0, comma)))] = std::stoi(line.substr(comma + 1));
    }
    ASSERT_EQ(order.size(), 150u);
    ASSERT_EQ(fold_correct.size(), 10u);
    std::vector<int> rows = learn::all_rows(d);
    learn::JavaRandom rnd(1);
    learn::randomize(rows, rnd);
    learn::stratify(d, rows, 10);
    EXPECT_EQ(rows, order);
    const std::vector<learn::Fold> folds = learn::cross_validation_folds(d, learn::all_rows(d), 10, 1);
    const learn::CrossValidation cv = learn::cross_validate(
        [] { return std::make_unique<learn::J48>(); }, d, learn::all_rows(d), 10, 1);
    for (int f = 0; f < 10; ++f) {
        EXPECT_EQ(folds[static_cast<std::size_t>(f)].test.size(), 15u);
        for (int r : folds[static_cast<std::size_t>(f)].test) EXPECT_EQ(fold_of[static_cast<std::size_t>(r)], f) << r;
        EXPECT_EQ(folds[static_cast<std::size_t>(f)].train.size(), 135u);
        EXPECT_EQ(cv.fold_correct[static_cast<std::size_t>(f)], fold_correct[static_cast<std::size_t>(f)]) << "fold " << f;
    }
    EXPECT_EQ(cv.eval.correct(), 144);
}

TEST(JavaRandom, MatchesJavaUtilRandom) {
    // Values printed by java.util.Random (OpenJDK 17): new Random(42): nextInt(10) x5, nextInt() bits, nextDouble().
    learn::JavaRandom r(42);
    const int want[] = {0, 3, 8, 4, 0};
    for (int w : want) EXPECT_EQ(r.next_int(10), w);
    learn::JavaRandom r2(1);
    EXPECT_EQ(r2.next_int(16), 11);  // power-of-two bound path
    learn::JavaRandom r4(-7);  // a bound near 2^30: the redraw path, and a negative seed
    EXPECT_EQ(r4.next_int(1000000007), 577934662);
    EXPECT_EQ(r4.next_int(3), 0);
    learn::JavaRandom r3(0);
    EXPECT_DOUBLE_EQ(r3.next_double(), 0.730967787376657);
}

TEST(C45Stats, AddErrsAndNormalQuantile) {
    EXPECT_NEAR(learn::normal_inverse(0.75), 0.6744897501960817, 1e-15);
    EXPECT_NEAR(learn::normal_inverse(0.975), 1.959963984540054, 1e-14);
    // e = 0: N (1 - CF^(1/N)); e >= N - 0.5: N - e.
    EXPECT_NEAR(learn::c45_add_errors(6, 0, 0.25f), 6 * (1 - std::pow(0.25, 1.0 / 6)), 1e-12);
    EXPECT_DOUBLE_EQ(learn::c45_add_errors(3, 2.6, 0.25f), 0.4);
    EXPECT_GT(learn::c45_add_errors(100, 10, 0.25f), learn::c45_add_errors(100, 10, 0.5f));
}
