// avoid_train: the avoid behaviour's C4.5 tree (thesis 4.2) from the simulated field or from
// labelled frames of the robot's camera. The data is written as ARFF (thesis attribute names,
// class `collision` {0,1}), read back, and trained with the j48 tool's code (tools/learn), so
// `j48 -t DATA.arff -M 10` prints the same tree. See docs/learning.md.
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "firmware/config.hpp"
#include "tools/learn/avoid_data.hpp"
#include "tools/learn/c45.hpp"
#include "tools/learn/j48_run.hpp"
#include "tools/learn/options.hpp"

namespace {

int usage(const char* msg) {
    if (msg) std::fprintf(stderr, "avoid_train: %s\n", msg);
    std::fprintf(stderr,
                 "usage: avoid_train [--config FILE] [--paths N] [--seed S] [--collide-cm D] [--step-cm S]\n"
                 "                   [--frames DIR] [--arff FILE] [-C 0.25] [-M 2] [--out FILE.j48]\n"
                 "                   [--test MODEL.j48] [--no-progress]\n"
                 "  Data from the simulated field (default): N straight drives (600) from random poses,\n"
                 "  one frame every S cm (2.4: 40 cm/s at 17 Hz); class collision = 1 when the robot can\n"
                 "  drive less than D cm (22) straight on; S also seeds poses and camera noise.\n"
                 "  --frames DIR: data from recorded frames instead, DIR/labels.csv 'frame,collision'.\n"
                 "  --arff: write the data (frames with a wall line) as ARFF. -C, -M: J48's options\n"
                 "  (--cf, --min-leaf are the same). --test: no learning, the model's answers on the data.\n");
    return 2;
}

struct Args {
    std::string config = "config/soccer.ini", frames, arff, out, test;
    learn::AvoidSimOptions sim;
    learn::J48Options tree;
    bool progress = true;
};

bool parse_args(int argc, char** argv, Args& a, std::string& why) {
    for (int i = 1; i < argc; ++i) {
        const std::string k = argv[i];
        if (k == "--no-progress") { a.progress = false; continue; }
        if (i + 1 >= argc) { why = "option " + k + " needs a value (or is unknown)"; return false; }
        const char* v = argv[++i];
        long n = 0;
        double x = 0;
        if (k == "--config") a.config = v;
        else if (k == "--frames") a.frames = v;
        else if (k == "--arff") a.arff = v;
        else if (k == "--out") a.out = v;
        else if (k == "--test") a.test = v;
        else if (k == "--paths" && learn::parse_int_arg(v, n) && n >= 1 && n <= 1000000) a.sim.paths = static_cast<int>(n);
        else if (k == "--seed" && learn::parse_int_arg(v, n)) a.sim.seed = n;
        else if (k == "--collide-cm" && learn::parse_double_arg(v, x) && x > 0) a.sim.collide_cm = x;
        else if (k == "--step-cm" && learn::parse_double_arg(v, x) && x > 0) a.sim.step_cm = x;
        else if ((k == "-M" || k == "--min-leaf") && learn::parse_int_arg(v, n) && n >= 1) a.tree.min_instances = static_cast<int>(n);
        else if ((k == "-C" || k == "--cf") && learn::parse_double_arg(v, x) && x > 0 && x <= 0.5) a.tree.confidence = static_cast<float>(x);
        else { why = "bad option or value: " + k + " " + v; return false; }
    }
    return true;
}

std::string source_text(const Args& a) {
    if (!a.frames.empty()) return "--config " + a.config + " --frames " + a.frames;
    char b[200];
    std::snprintf(b, sizeof b, "--config %s --paths %d --seed %lld --collide-cm %g --step-cm %g", a.config.c_str(),
                  a.sim.paths, static_cast<long long>(a.sim.seed), a.sim.collide_cm, a.sim.step_cm);
    return b;
}

bool write_file(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    return static_cast<bool>(f << text) && static_cast<bool>(f.flush());
}

// The model's answers on the data: collisions caught, safe frames flagged.
int test_model(const Args& a, const learn::Dataset& d) {
    behaviors::J48Tree model;
    std::string err;
    if (!model.load(a.test.c_str(), behaviors::line_feature_schema(), err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    const int one = model.class_index("1");
    long tp = 0, fn = 0, fp = 0, tn = 0;
    for (std::size_t r = 0; r < d.rows(); ++r) {
        const bool say = model.classify(d.row(r)) == one;
        (d.class_of(r) == 1 ? (say ? tp : fn) : (say ? fp : tn))++;
    }
    std::printf("%s on %zu frames with a line: collisions caught %ld/%ld (%.1f%%), false collisions %ld/%ld (%.1f%%)\n",
                a.test.c_str(), d.rows(), tp, tp + fn, tp + fn ? 100.0 * tp / (tp + fn) : 0.0, fp, fp + tn,
                fp + tn ? 100.0 * fp / (fp + tn) : 0.0);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Args a;
    std::string err;
    if (!parse_args(argc, argv, a, err)) return usage(err.c_str());
    a.sim.progress = a.progress;
    fw::Config cfg;
    if (!fw::load_config(a.config.c_str(), cfg, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    learn::Dataset collected = learn::avoid_dataset(a.frames.empty() ? "avoid-sim" : "avoid-frames");
    learn::AvoidCounts n;
    bool ok;
    if (a.frames.empty()) {
        ok = learn::collect_avoid_sim(cfg, a.sim, collected, n, err);
    } else {
        std::unique_ptr<learn::FrameSource> src = learn::open_frames_directory(a.frames, err);
        ok = src && learn::collect_avoid_frames(*src, cfg.vision, collected, n, err);
    }
    if (!ok) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    std::fprintf(stderr, "avoid_train: %ld frames, %zu with a line (%ld collision), %ld without (%ld collision)\n",
                 n.frames, collected.rows(), n.collisions, n.no_line, n.no_line_collision);
    // The data as ARFF, and what is learned is that ARFF read back, as j48 reads it.
    const std::string arff = learn::to_arff(collected);
    learn::Dataset d;
    if (!learn::parse_arff(arff, "avoid_train", d, err) || !learn::set_class(d, "", "avoid_train", err)) {
        std::fprintf(stderr, "avoid_train: %s\n", err.c_str());
        return 1;
    }
    if (!a.arff.empty() && !write_file(a.arff, arff)) {
        std::fprintf(stderr, "avoid_train: cannot write %s\n", a.arff.c_str());
        return 1;
    }
    if (!a.test.empty()) return test_model(a, d);
    if (d.rows() < 4) {
        std::fprintf(stderr, "avoid_train: too few frames with a line (%zu)\n", d.rows());
        return 1;
    }
    learn::J48 tree(a.tree);
    tree.train(d, learn::all_rows(d));
    char head[400];
    std::snprintf(head, sizeof head,
                  "Avoid model made by avoid_train %s\n%s(the tree j48 -t prints for its --arff data): %zu frames with a wall line,\n"
                  "%ld collisions (less than %g cm of straight travel left). Classes 1 = collision, 0 = none.",
                  source_text(a).c_str(), a.tree.weka_options().c_str(), d.rows(), n.collisions, a.sim.collide_cm);
    const std::string text = learn::j48_model_file(tree, head);
    behaviors::J48Tree check;  // the firmware's own reader must accept it
    if (!check.parse(text, "avoid_train", behaviors::line_feature_schema(), err)) {
        std::fprintf(stderr, "avoid_train: the firmware's reader refuses the tree: %s\n", err.c_str());
        return 1;
    }
    std::fprintf(stderr, "avoid_train: %d leaves, size %d\n", tree.leaves(), tree.size());
    if (a.out.empty()) {
        std::fputs(text.c_str(), stdout);
    } else if (!write_file(a.out, text)) {
        std::fprintf(stderr, "avoid_train: cannot write %s\n", a.out.c_str());
        return 1;
    }
    return 0;
}
