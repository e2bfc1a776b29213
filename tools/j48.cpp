// j48: Weka's J48 on an ARFF or CSV file, with Weka's command line and output.
//   j48 -t FILE [-C 0.25] [-M 2] [-U] [-S] [-x 10] [-s 1] [-c INDEX] [-no-cv] [-d MODEL_OUT]
//       [--no-progress]
// Exit status: 0 done, 2 bad usage or a malformed data file ("FILE:LINE: message").
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "tools/learn/dataset.hpp"
#include "tools/learn/j48_run.hpp"
#include "tools/learn/options.hpp"

namespace {

int usage(const char* msg) {
    if (msg) std::fprintf(stderr, "j48: %s\n", msg);
    std::fprintf(stderr,
                 "usage: j48 -t FILE [-C 0.25] [-M 2] [-U] [-S] [-x 10] [-s 1] [-c INDEX] [-no-cv]\n"
                 "           [-d MODEL_OUT] [--no-progress]\n"
                 "  FILE: ARFF, or CSV (name ending .csv: header row, class = last column)\n"
                 "  -C confidence for pruning (0 < C <= 0.5), -M minimum instances per leaf,\n"
                 "  -U unpruned tree, -S no subtree raising, -x folds, -s seed of the fold assignment,\n"
                 "  -c class attribute (1-based, 'first' or 'last'), -no-cv training-set results only,\n"
                 "  -d write the tree in the J48 text format the firmware loads (models/*.j48).\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    learn::J48RunOptions o;
    o.progress = true;
    std::string file, class_spec, model_out;
    bool set_c = false, set_s = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has_value = i + 1 < argc;
        long n = 0;
        double v = 0;
        if (a == "-U" || a == "-S" || ((a == "-C" || a == "-M") && has_value))
            o.typed_options += a + " " + (a == "-C" || a == "-M" ? std::string(argv[i + 1]) + " " : "");
        if (a == "-U") o.tree.unpruned = true;
        else if (a == "-S") { o.tree.subtree_raising = false; set_s = true; }
        else if (a == "-no-cv") o.cross_validate = false;
        else if (a == "--no-progress") o.progress = false;
        else if (!has_value) return usage(("option " + a + " needs a value (or is unknown)").c_str());
        else if (a == "-t") file = argv[++i];
        else if (a == "-c") class_spec = argv[++i];
        else if (a == "-d") model_out = argv[++i];
        else if (a == "-C") {
            if (!learn::parse_double_arg(argv[++i], v) || !(v > 0 && v <= 0.5)) return usage("-C needs a number in (0, 0.5]");
            o.tree.confidence = static_cast<float>(v);
            set_c = true;
        } else if (a == "-M") {
            if (!learn::parse_int_arg(argv[++i], n) || n < 1 || n > 1000000) return usage("-M needs a whole number >= 1");
            o.tree.min_instances = static_cast<int>(n);
        } else if (a == "-x") {
            if (!learn::parse_int_arg(argv[++i], n) || n < 2 || n > 1000) return usage("-x needs a whole number >= 2");
            o.folds = static_cast<int>(n);
        } else if (a == "-s") {
            if (!learn::parse_int_arg(argv[++i], n)) return usage("-s needs a whole number");
            o.seed = n;
        } else {
            return usage(("unknown option " + a).c_str());
        }
    }
    if (file.empty()) return usage("no training file (-t FILE)");
    if (o.tree.unpruned && set_c) return usage("-C makes no sense for an unpruned tree (-U), as Weka says");
    if (o.tree.unpruned && set_s) return usage("-S makes no sense for an unpruned tree (-U), as Weka says");
    learn::Dataset d;
    std::string err;
    if (!learn::read_dataset(file, class_spec, d, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    if (o.cross_validate && static_cast<long>(d.rows()) < o.folds) {
        std::fprintf(stderr, "%s:0: %zu instances, fewer than the %d folds\n", file.c_str(), d.rows(), o.folds);
        return 2;
    }
    const learn::J48Run run = learn::run_j48(d, o);
    std::fputs(learn::weka_report(run, o).c_str(), stdout);
    if (!model_out.empty()) {
        const std::string text = learn::j48_model_file(
            run.model, "J48 model made by j48 -t " + file + " " + o.tree.weka_options() + "(" +
                           std::to_string(d.rows()) + " instances, class '" + d.class_attribute().name + "').");
        std::ofstream out(model_out, std::ios::binary);
        if (!(out << text) || !out.flush()) {
            std::fprintf(stderr, "j48: cannot write %s\n", model_out.c_str());
            return 1;
        }
    }
    return 0;
}
