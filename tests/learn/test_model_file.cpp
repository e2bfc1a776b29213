// j48 -d: the model file the firmware loads. The firmware's own reader (behaviors/j48.hpp)
// accepts what j48 writes, and answers every row as the learner does.
#include <gtest/gtest.h>

#include <cmath>

#include "behaviors/j48.hpp"
#include "tests/learn/learn_util.hpp"
#include "tools/learn/c45.hpp"
#include "tools/learn/j48_run.hpp"
#include "tools/learn/schema.hpp"

using learn_test::load;

namespace {

int argmax(const std::vector<double>& p) {
    int k = 0;
    for (std::size_t i = 1; i < p.size(); ++i)
        if (p[i] > p[static_cast<std::size_t>(k)]) k = static_cast<int>(i);
    return k;
}

// Loads the model text with the firmware's reader and compares its answers on every row whose
// route meets no missing value; returns how many rows were compared.
int compare(const learn::Dataset& d, const learn::J48& m, const std::string& text) {
    learn::DatasetSchema schema(d);
    behaviors::J48Tree fw;
    std::string err;
    EXPECT_TRUE(fw.parse(text, "model.j48", schema, err)) << err << "\n" << text;
    EXPECT_EQ(fw.leaf_count(), m.leaves());
    EXPECT_EQ(fw.node_count(), m.size());
    int compared = 0;
    std::vector<double> p(static_cast<std::size_t>(d.class_count()));
    for (std::size_t r = 0; r < d.rows(); ++r) {
        const int c = fw.classify(d.row(r));
        if (c < 0) continue;
        m.distribution(d.row(r), p.data());
        EXPECT_EQ(std::string(fw.class_label(c)), d.class_attribute().values[static_cast<std::size_t>(argmax(p))]) << r;
        ++compared;
    }
    return compared;
}

}  // namespace

TEST(ModelFile, FirmwareReaderLoadsJ48OutputAndPredictsTheSame) {
    for (const char* f : {"tests/data/c45/iris.arff", "tests/data/c45/weather.numeric.arff",
                          "tests/data/learn/labor.arff", "tests/data/learn/segment-challenge.arff"}) {
        const learn::Dataset d = load(f);
        learn::J48 m;
        m.train(d, learn::all_rows(d));
        const std::string text = learn::j48_model_file(m, std::string("J48 model of ") + f);
        EXPECT_GT(compare(d, m, text), static_cast<int>(d.rows()) / 3) << f;
    }
}

TEST(ModelFile, UnprunedTreeLoadsToo) {
    const learn::Dataset d = load("tests/data/c45/iris.arff");
    learn::J48Options o;
    o.unpruned = true;
    learn::J48 m(o);
    m.train(d, learn::all_rows(d));
    EXPECT_EQ(compare(d, m, learn::j48_model_file(m, "")), 150);
}

TEST(ModelFile, J48ToolWritesTheModelWithDashD) {
    const std::string out = "/tmp/learn-model-" + std::to_string(getpid()) + ".j48";
    const learn_test::Outcome o =
        learn_test::run(learn_test::tool("j48") + " -t tests/data/c45/iris.arff -no-cv -d " + out);
    ASSERT_EQ(o.status, 0) << o.out;
    EXPECT_EQ(o.out.find("Stratified cross-validation"), std::string::npos);  // -no-cv
    EXPECT_EQ(o.out.find('\r'), std::string::npos);  // stderr is a pipe here: no progress bar
    const std::string text = learn_test::read_text(out);
    std::remove(out.c_str());
    EXPECT_EQ(text.rfind("J48 model made by j48 -t tests/data/c45/iris.arff -C 0.25 -M 2 (150 instances", 0), 0u) << text;
    const learn::Dataset d = load("tests/data/c45/iris.arff");
    learn::J48 m;
    m.train(d, learn::all_rows(d));
    EXPECT_NE(text.find(m.text()), std::string::npos);
    EXPECT_EQ(compare(d, m, text), 150);
}

TEST(Progress, BarOnATerminalOnlyAndNotWithNoProgress) {
    // script(1) gives the tool a terminal; its stdout goes to /dev/null, so what comes back is stderr.
    if (learn_test::run("command -v script").status != 0) GTEST_SKIP() << "script(1) not installed";
    const std::string j48 = learn_test::tool("j48") + " -t tests/data/c45/iris.arff";
    const learn_test::Outcome tty = learn_test::run("script -qec '" + j48 + " >/dev/null' /dev/null");
    EXPECT_NE(tty.out.find("\rj48: cross-validation ["), std::string::npos) << tty.out;
    EXPECT_NE(tty.out.find("10/10"), std::string::npos) << tty.out;
    const learn_test::Outcome off = learn_test::run("script -qec '" + j48 + " --no-progress >/dev/null' /dev/null");
    EXPECT_EQ(off.out.find("cross-validation ["), std::string::npos) << off.out;
}
