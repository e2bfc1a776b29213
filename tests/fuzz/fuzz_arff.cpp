// libFuzzer target of the ARFF and CSV readers (tools/learn): the first byte picks the format,
// the rest is the file. A file that reads must hold consistent values, write back as ARFF that
// reads to the same values, and (when small) train J48 and answer without fault.
// (The entry point only exists with -DLEARN_FUZZ_MAIN, so the g++ test build ignores this file.)
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tools/learn/c45.hpp"
#include "tools/learn/dataset.hpp"
#include "tools/learn/folds.hpp"

int learn_fuzz_one(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
    learn::Dataset d;
    std::string err;
    const bool csv = data[0] & 1;
    const bool ok = csv ? learn::parse_csv(text, "fuzz.csv", d, err) : learn::parse_arff(text, "fuzz.arff", d, err);
    if (!ok) {
        if (err.rfind(csv ? "fuzz.csv:" : "fuzz.arff:", 0) != 0) std::abort();  // every error names the file
        return 0;
    }
    if (d.attributes.empty() || d.values.size() != d.rows() * d.attributes.size()) std::abort();
    for (std::size_t r = 0; r < d.rows(); ++r)
        for (int a = 0; a < d.attribute_count(); ++a) {
            const double v = d.at(r, a);
            const learn::Attribute& at = d.attributes[static_cast<std::size_t>(a)];
            if (std::isnan(v)) continue;
            if (!std::isfinite(v)) std::abort();
            if (at.nominal && (v < 0 || v >= static_cast<double>(at.values.size()) || v != std::floor(v))) std::abort();
        }
    learn::Dataset back;
    if (!learn::parse_arff(learn::to_arff(d), "back.arff", back, err)) std::abort();
    if (back.values.size() != d.values.size()) std::abort();
    for (std::size_t i = 0; i < d.values.size(); ++i)
        if (!(back.values[i] == d.values[i] || (std::isnan(back.values[i]) && std::isnan(d.values[i])))) std::abort();
    if (d.rows() <= 64 && learn::set_class(d, "", "fuzz", err)) {
        learn::J48 m;
        m.train(d, learn::all_rows(d));
        double p[256];
        if (d.class_count() <= 256)
            for (std::size_t r = 0; r < d.rows(); ++r) m.distribution(d.row(r), p);
        if (m.text().empty()) std::abort();
    }
    return 0;
}

#ifdef LEARN_FUZZ_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { return learn_fuzz_one(data, size); }
#endif
