// The other learners of Table 4.2: each learns a separable toy set perfectly under
// cross-validation, and on iris (10 folds, seed 1) gives Weka 3.6's figure: naive Bayes and
// ConjunctiveRule exactly (144 and 100 of 150), SMO-like SVM 144, MLP within 2 points of 97.33 %.
// On Weka's sample data (tests/data/learn) naive Bayes and ConjunctiveRule give Weka 3.6.14's
// correct counts exactly. The learners tool prints Table 4.2's layout.
#include <gtest/gtest.h>

#include "tests/learn/learn_util.hpp"
#include "tools/learn/evaluation.hpp"
#include "tools/learn/learners.hpp"

using learn_test::load;

namespace {

// Two classes apart on x0 (a: 0 .. 0.29, b: 0.7 .. 0.99) with a nominal attribute that agrees with it and
// a noise attribute.
learn::Dataset toy() {
    learn::Dataset d;
    d.relation = "toy";
    d.attributes = {learn::Attribute{"x0", false, {}}, learn::Attribute{"colour", true, {"red", "blue"}},
                    learn::Attribute{"noise", false, {}}, learn::Attribute{"cls", true, {"a", "b"}}};
    d.class_index = 3;
    for (int i = 0; i < 60; ++i) {
        const int c = i % 2;
        const double x = (c ? 0.7 : 0.0) + 0.01 * (i / 2);
        d.values.insert(d.values.end(), {x, static_cast<double>(c), static_cast<double>((i * 7) % 11), static_cast<double>(c)});
    }
    return d;
}

double cv_correct(std::unique_ptr<learn::Classifier> (*make)(), const learn::Dataset& d) {
    return learn::cross_validate([&] { return make(); }, d, learn::all_rows(d), 10, 1).eval.correct();
}

}  // namespace

TEST(Learners, EachLearnsASeparableToySet) {
    const learn::Dataset d = toy();
    for (const learn::LearnerEntry& e : learn::table42_learners()) EXPECT_EQ(cv_correct(e.make, d), 60) << e.name;
}

TEST(Learners, NaiveBayesMatchesWekaOnIrisAndWeather) {
    EXPECT_EQ(cv_correct(learn::make_naive_bayes, load("tests/data/c45/iris.arff")), 144);           // 96.0 %
    EXPECT_EQ(cv_correct(learn::make_naive_bayes, load("tests/data/c45/weather.numeric.arff")), 9);  // 64.29 %
    EXPECT_EQ(cv_correct(learn::make_naive_bayes, load("tests/data/learn/labor.arff")), 51);         // missing values
}

TEST(Learners, ConjunctiveRuleMatchesWekaOnIrisWeatherLabor) {
    EXPECT_EQ(cv_correct(learn::make_conjunctive_rule, load("tests/data/c45/iris.arff")), 100);  // 66.67 %
    EXPECT_EQ(cv_correct(learn::make_conjunctive_rule, load("tests/data/c45/weather.numeric.arff")), 9);
    EXPECT_EQ(cv_correct(learn::make_conjunctive_rule, load("tests/data/learn/labor.arff")), 44);  // 77.19 %, missing values
}

// Weka 3.6.14's correct counts, `java -cp /usr/share/java/weka.jar weka.classifiers.<scheme> -t FILE`
// (10 folds, seed 1), on its sample data: nominal with missing values (breast-cancer, vote,
// soybean), mixed (credit-g), numeric (diabetes, glass, segment-challenge), tiny nominal.
namespace {
struct WekaCounts {
    const char* file;
    double naive_bayes, conjunctive_rule;
};
const WekaCounts kWekaSamples[] = {
    {"tests/data/learn/breast-cancer.arff", 205, 188},   // of 286
    {"tests/data/learn/credit-g.arff", 754, 695},        // of 1,000
    {"tests/data/learn/diabetes.arff", 586, 528},        // of 768
    {"tests/data/learn/glass.arff", 104, 95},            // of 214
    {"tests/data/learn/contact-lenses.arff", 17, 15},    // of 24
    {"tests/data/learn/weather.nominal.arff", 8, 9},     // of 14
    {"tests/data/learn/vote.arff", 392, 412},            // of 435
    {"tests/data/learn/soybean.arff", 635, 179},         // of 683
    {"tests/data/learn/segment-challenge.arff", 1216, 455},  // of 1,500
};
}  // namespace

// A rule's nominal antecedent leaves the information of what it splits off as the next one's
// default: with the sign Weka's older source had, every rule stopped after its first nominal test
// (breast-cancer 190, credit-g 700).
TEST(Learners, ConjunctiveRuleGrowsPastANominalTestAsWeka) {
    EXPECT_EQ(cv_correct(learn::make_conjunctive_rule, load("tests/data/learn/breast-cancer.arff")), 188);
    EXPECT_EQ(cv_correct(learn::make_conjunctive_rule, load("tests/data/learn/credit-g.arff")), 695);
}

TEST(Learners, NaiveBayesAndConjunctiveRuleMatchWekaOnItsSampleData) {
    for (const WekaCounts& w : kWekaSamples) {
        const learn::Dataset d = load(w.file);
        ASSERT_GT(d.rows(), 0u) << w.file;
        EXPECT_EQ(cv_correct(learn::make_naive_bayes, d), w.naive_bayes) << w.file;
        EXPECT_EQ(cv_correct(learn::make_conjunctive_rule, d), w.conjunctive_rule) << w.file;
    }
}

TEST(Learners, SvmAndMlpNearWekasSmoAndMultilayerPerceptronOnIris) {
    const learn::Dataset iris = load("tests/data/c45/iris.arff");
    EXPECT_NEAR(cv_correct(learn::make_svm, iris), 144, 3);  // SMO: 96.0 %
    EXPECT_NEAR(cv_correct(learn::make_mlp, iris), 146, 3);  // MultilayerPerceptron: 97.33 %
}

TEST(Learners, ToolPrintsTable42Layout) {
    const learn_test::Outcome o =
        learn_test::run(learn_test::tool("learners") + " -t tests/data/c45/weather.numeric.arff --no-progress");
    ASSERT_EQ(o.status, 0) << o.out;
    EXPECT_NE(o.out.find("Machine learning algorithm   % correct, mean +- std   % correct overall (Weka)"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("\nC4.5                         70.00 +- 42.16 %         64.29 %\n"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("\nNaive Bayes "), std::string::npos);
    EXPECT_NE(o.out.find("\nSupport Vector Machines "), std::string::npos);
    const learn_test::Outcome bad = learn_test::run(learn_test::tool("learners") + " -t tests/data/c45/nothere.arff");
    EXPECT_EQ(bad.status, 2);
    EXPECT_EQ(bad.out, "tests/data/c45/nothere.arff:0: cannot open the file\n");
}
