// libFuzzer target for the J48 model reader. The first input byte picks the schema: the avoid
// tree's line features (numeric, as models/*.j48), Weka's iris (numeric) or weather (two nominal
// attributes); the rest is the model text. A tree that parses must be consistent (leaf count,
// node links, classes) and route any input vector, NaN, infinities, huge and fractional nominal
// values included, to a class or to -1 without a sanitizer report; a refusal must name its
// file and line. Entry point only with -DHARDEN_FUZZ_MAIN (see fuzz_ini.cpp).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "tests/behaviors/j48_schemas.hpp"

namespace {
void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "fuzz_j48: property broken: %s\n", what);
        std::abort();
    }
}

// Values a route may meet: ordinary ones and the hostile ones.
const double kProbe[] = {0.0, 1.0, 2.0, -1.0, 0.5, 2.920391, 31.0, 1e300, -1e300, 3e9, 40000.0,
                         std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::denorm_min()};
constexpr int kProbes = sizeof kProbe / sizeof kProbe[0];
}  // namespace

extern "C" int j48_fuzz_one(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const behaviors::AttributeSchema* schemas[] = {&behaviors::line_feature_schema(), &j48_test::kIris,
                                                   &j48_test::kWeather};
    const behaviors::AttributeSchema& schema = *schemas[data[0] % 3];
    const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
    static behaviors::J48Tree tree;
    std::string err;
    if (!tree.parse(text, "fuzz.j48", schema, err)) {
        check(err.rfind("fuzz.j48:", 0) == 0, "error does not name the file");
        const long line = std::strtol(err.c_str() + 9, nullptr, 10);
        long lines = 1;
        for (char c : text) lines += c == '\n';
        check(line >= 1 && line <= lines + 1, "error line outside the file");
        check(tree.empty(), "a refused tree is not empty");
        return 0;
    }
    // Structure: children link back to their parent; leaves counted once; classes in range.
    int leaves = 0;
    for (int i = 0; i < tree.node_count(); ++i) {
        const behaviors::J48Node& n = tree.node(i);
        if (n.kind == behaviors::J48NodeKind::leaf) {
            ++leaves;
            check(n.cls >= 0 && n.cls < tree.class_count(), "leaf class out of range");
            check(std::isfinite(n.weight) && n.errors <= n.weight, "leaf counts");
        } else {
            check(n.attr >= 0 && n.attr < schema.attribute_count(), "split attribute out of range");
            check(n.first_child > i, "child before its parent");
            for (int c = n.first_child; c >= 0; c = tree.node(c).next_sibling)
                check(tree.node(c).parent == i, "child does not name its parent");
        }
    }
    check(leaves == tree.leaf_count(), "leaf count");
    // Routing: every attribute takes probe values chosen by the input bytes.
    double x[16];
    for (std::size_t round = 0; round < 8; ++round) {
        for (int a = 0; a < schema.attribute_count(); ++a) {
            const std::uint8_t b = data[(1 + round * 7 + static_cast<std::size_t>(a) * 3) % size];
            x[a] = kProbe[b % kProbes];
        }
        const int leaf = tree.leaf_of(x);
        const int cls = tree.classify(x);
        check(leaf >= -1 && leaf < tree.node_count(), "leaf index out of range");
        check(cls >= -1 && cls < tree.class_count(), "class out of range");
        check((leaf < 0) == (cls < 0), "leaf and class disagree");
        if (leaf >= 0) check(tree.reachable(leaf), "an input reached an unreachable leaf");
    }
    return 0;
}

#ifdef HARDEN_FUZZ_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return j48_fuzz_one(data, size);
}
#endif
