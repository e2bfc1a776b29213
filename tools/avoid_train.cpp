// avoid_train: derives the simulator's avoid tree. Drives the simulated camera straight toward
// the walls from random poses, measures the wall-line features the firmware's vision gives, labels
// each frame by how far the robot could still drive straight on (the sim's own collision
// geometry), and grows a C4.5 tree on them, written in Weka's J48 text format (models/*.j48).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "firmware/config.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "vision/pipeline.hpp"

namespace {

constexpr int kA = behaviors::kLineAttributeCount;

struct Sample {
    double x[kA];
    int cls;  // 1 collision, 0 none
};

int usage() {
    std::fprintf(stderr,
                 "usage: avoid_train [--config FILE] [--paths N] [--seed S] [--collide-cm D]\n"
                 "                   [--step-cm S] [--min-leaf M] [--cf C] [--out FILE.j48] [--arff FILE]\n"
                 "                   [--test MODEL.j48]\n"
                 "  N straight drives (default 600) from random poses at random headings, one frame\n"
                 "  every S cm (default 2.4: 40 cm/s at 17 Hz); a frame is a collision (class 1) when\n"
                 "  the robot can drive less than D cm (default 22) straight on before touching a\n"
                 "  wall. The tree: C4.5 with gain ratio, at least M (2) instances per leaf, pessimistic\n"
                 "  pruning at confidence C (0.25), as Weka's J48 -C 0.25 -M 2 without subtree raising.\n"
                 "  --test: no learning; the given model's answers on the frames (held-out data with\n"
                 "  another --seed).\n");
    return 2;
}

// How far the robot can drive straight on from p before it no longer fits the field.
double free_cm(const hal::sim::WorldConfig& w, hal::sim::Pose2 p, double max_cm) {
    const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
    double d = 0;
    while (d < max_cm) {
        hal::sim::Pose2 q = p;
        q.x_cm += c * (d + 0.5);
        q.y_cm += s * (d + 0.5);
        if (!hal::sim::World::robot_fits(w, q)) return d;
        d += 0.5;
    }
    return max_cm;
}

// ---- C4.5 ----
double entropy(double n0, double n1) {
    double e = 0, n = n0 + n1;
    if (n0 > 0) e -= n0 / n * std::log2(n0 / n);
    if (n1 > 0) e -= n1 / n * std::log2(n1 / n);
    return e;
}

// Weka's Stats.addErrs: extra errors of the upper confidence bound at cf.
double add_errs(double n, double e, double cf) {
    if (e < 1) {
        const double base = n * (1 - std::pow(cf, 1 / n));
        if (e == 0) return base;
        return base + e * (add_errs(n, 1, cf) - base);
    }
    if (e + 0.5 >= n) return std::max(n - e, 0.0);
    const double z = 0.6744897501960817;  // normal quantile at 1 - 0.25
    const double f = (e + 0.5) / n;
    const double r = (f + z * z / (2 * n) + z * std::sqrt(f / n - f * f / n + z * z / (4 * n * n))) / (1 + z * z / n);
    return r * n - e;
}

struct Node {
    int attr = -1;  // -1 leaf
    double thr = 0;
    std::unique_ptr<Node> le, gt;
    double n0 = 0, n1 = 0;
    int cls() const { return n1 > n0 ? 1 : 0; }
    double errs() const { return std::min(n0, n1); }
};

struct Learner {
    int min_leaf = 2;
    double cf = 0.25;

    std::unique_ptr<Node> grow(std::vector<const Sample*>& s) {
        auto node = std::make_unique<Node>();
        for (const Sample* p : s) (p->cls ? node->n1 : node->n0) += 1;
        const double n = static_cast<double>(s.size());
        if (node->n0 == 0 || node->n1 == 0 || n < 2 * min_leaf) return node;
        const double h = entropy(node->n0, node->n1);
        // Every attribute's best threshold (by gain, with J48's MDL correction).
        struct Cand { int a; double thr, gain, ratio; };
        std::vector<Cand> cands;
        std::vector<const Sample*> v = s;
        for (int a = 0; a < kA; ++a) {
            std::sort(v.begin(), v.end(), [a](const Sample* p, const Sample* q) { return p->x[a] < q->x[a]; });
            double l0 = 0, l1 = 0;
            double best_gain = -1, best_thr = 0, best_split = 0;
            int distinct = 0;
            for (std::size_t i = 0; i + 1 < v.size(); ++i) {
                (v[i]->cls ? l1 : l0) += 1;
                if (v[i]->x[a] == v[i + 1]->x[a]) continue;
                ++distinct;
                const double nl = l0 + l1, nr = n - nl;
                if (nl < min_leaf || nr < min_leaf) continue;
                const double g = h - (nl / n) * entropy(l0, l1) - (nr / n) * entropy(node->n0 - l0, node->n1 - l1);
                if (g > best_gain) {
                    best_gain = g;
                    best_thr = v[i]->x[a];
                    best_split = entropy(nl, nr);
                }
            }
            if (best_gain <= 0) continue;
            const double gain = best_gain - std::log2(static_cast<double>(std::max(distinct, 1))) / n;
            if (gain <= 0 || best_split <= 0) continue;
            cands.push_back({a, best_thr, gain, gain / best_split});
        }
        if (cands.empty()) return node;
        double mean_gain = 0;
        for (const Cand& c : cands) mean_gain += c.gain;
        mean_gain /= static_cast<double>(cands.size());
        const Cand* best = nullptr;
        for (const Cand& c : cands)
            if (c.gain >= mean_gain - 1e-3 && (!best || c.ratio > best->ratio)) best = &c;
        std::vector<const Sample*> le, gt;
        for (const Sample* p : s) (p->x[best->a] <= best->thr ? le : gt).push_back(p);
        node->attr = best->a;
        node->thr = best->thr;
        node->le = grow(le);
        node->gt = grow(gt);
        return node;
    }

    // Pessimistic error of a subtree; replaces it by a leaf where that is no worse.
    double prune(Node& nd) {
        const double n = nd.n0 + nd.n1;
        const double leaf = nd.errs() + add_errs(n, nd.errs(), cf);
        if (nd.attr < 0) return leaf;
        const double sub = prune(*nd.le) + prune(*nd.gt);
        if (leaf <= sub + 0.1) {
            nd.attr = -1;
            nd.le.reset();
            nd.gt.reset();
            return leaf;
        }
        return sub;
    }
};

void count(const Node& n, int& leaves, int& size) {
    ++size;
    if (n.attr < 0) {
        ++leaves;
        return;
    }
    count(*n.le, leaves, size);
    count(*n.gt, leaves, size);
}

std::string num(double v) {
    char b[64];
    if (v == std::floor(v) && std::fabs(v) < 1e9) {
        std::snprintf(b, sizeof b, "%.0f", v);
    } else {
        std::snprintf(b, sizeof b, "%.6f", v);
        std::string s = b;
        while (!s.empty() && s.back() == '0') s.pop_back();
        return s;
    }
    return b;
}

void leaf_text(const Node& n, std::string& out) {
    char b[96];
    const double e = n.errs();
    if (e > 0)
        std::snprintf(b, sizeof b, ": %d (%.1f/%.1f)\n", n.cls(), n.n0 + n.n1, e);
    else
        std::snprintf(b, sizeof b, ": %d (%.1f)\n", n.cls(), n.n0 + n.n1);
    out += b;
}

void print(const Node& n, int depth, const char* const* names, std::string& out) {
    const Node* kids[2] = {n.le.get(), n.gt.get()};
    for (int k = 0; k < 2; ++k) {
        for (int d = 0; d < depth; ++d) out += "|   ";
        out += names[n.attr];
        out += k == 0 ? " <= " : " > ";
        out += num(n.thr);
        if (kids[k]->attr < 0) {
            leaf_text(*kids[k], out);
        } else {
            out += "\n";
            print(*kids[k], depth + 1, names, out);
        }
    }
}

// A model's answers against the labels: collisions caught / missed, false alarms / quiet.
struct Confusion {
    long tp = 0, fn = 0, fp = 0, tn = 0;
};
Confusion score(const behaviors::J48Tree& tree, const std::vector<Sample>& data) {
    const int collision = tree.class_index("1");
    Confusion c;
    for (const Sample& smp : data) {
        const bool say = tree.classify(smp.x) == collision;
        (smp.cls ? (say ? c.tp : c.fn) : (say ? c.fp : c.tn))++;
    }
    return c;
}

}  // namespace

int main(int argc, char** argv) {
    const char* config = "config/soccer.ini";
    int paths = 600;
    unsigned seed = 1;
    double collide_cm = 22, step_cm = 2.4, cf = 0.25;
    int min_leaf = 2;
    std::string out_path, arff_path, test_path;
    for (int i = 1; i < argc; i += 2) {
        if (i + 1 >= argc) return usage();
        const std::string a = argv[i];
        const char* v = argv[i + 1];
        if (a == "--config") config = v;
        else if (a == "--paths") paths = std::atoi(v);
        else if (a == "--seed") seed = static_cast<unsigned>(std::atoi(v));
        else if (a == "--collide-cm") collide_cm = std::atof(v);
        else if (a == "--step-cm") step_cm = std::atof(v);
        else if (a == "--min-leaf") min_leaf = std::atoi(v);
        else if (a == "--cf") cf = std::atof(v);
        else if (a == "--out") out_path = v;
        else if (a == "--arff") arff_path = v;
        else if (a == "--test") test_path = v;
        else return usage();
    }
    if (paths < 1 || step_cm <= 0 || collide_cm <= 0 || min_leaf < 1 || cf <= 0 || cf >= 0.5) return usage();
    fw::Config cfg;
    std::string err;
    if (!fw::load_config(config, cfg, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    cfg.apply_camera_model();
    cfg.sim.camera.seed = seed;
    auto world = std::make_unique<hal::sim::World>(cfg.sim.world);
    auto cam = std::make_unique<hal::sim::SimCamera>(*world, cfg.sim.camera);
    auto pipe = std::make_unique<vision::Pipeline>();
    const char* perr = nullptr;
    if (!pipe->init(cfg.vision, &perr)) {
        std::fprintf(stderr, "avoid_train: %s\n", perr);
        return 1;
    }
    auto frame = std::make_unique<hal::CameraFrame>();
    const hal::sim::WorldConfig& wc = cfg.sim.world;

    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Sample> data;
    long frames = 0, no_line = 0, no_line_collide = 0;
    std::int64_t index = 0;
    for (int q = 0; q < paths; ++q) {
        hal::sim::SceneState s;
        do {
            s.robot = hal::sim::Pose2{-88 + 176 * u(rng), -58 + 116 * u(rng), -M_PI + 2 * M_PI * u(rng)};
        } while (!hal::sim::World::robot_fits(wc, s.robot));
        // The ball somewhere in the field, clear of the robot's path start (it may hide the line).
        do {
            s.ball_x_cm = -80 + 160 * u(rng);
            s.ball_y_cm = -50 + 100 * u(rng);
        } while (!hal::sim::World::ball_fits(wc, s.ball_x_cm, s.ball_y_cm) ||
                 hal::sim::World::ball_clearance(wc, s.robot, s.ball_x_cm, s.ball_y_cm) < 2);
        const double c = std::cos(s.robot.theta_rad), sn = std::sin(s.robot.theta_rad);
        for (int f = 0; f < 200; ++f, ++index) {
            if (!hal::sim::World::robot_fits(wc, s.robot)) break;
            if (hal::sim::World::ball_clearance(wc, s.robot, s.ball_x_cm, s.ball_y_cm) < 1) break;
            const double d = free_cm(wc, s.robot, 150);
            cam->render_scene(s, index, index * cfg.loop.period_us, *frame, nullptr);
            vision::Percept p;
            pipe->process(vision::view(static_cast<const vision::CaptureImage&>(frame->image)), index, p);
            ++frames;
            const int cls = d < collide_cm ? 1 : 0;
            if (!p.line_seen) {
                ++no_line;
                no_line_collide += cls;
            } else {
                Sample smp;
                behaviors::line_feature_values(p.line_features, smp.x);
                smp.cls = cls;
                data.push_back(smp);
            }
            s.robot.x_cm += c * step_cm;
            s.robot.y_cm += sn * step_cm;
        }
    }
    long pos = 0;
    for (const Sample& smp : data) pos += smp.cls;
    std::fprintf(stderr, "avoid_train: %ld frames, %zu with a line (%ld collision), %ld without (%ld collision)\n",
                 frames, data.size(), pos, no_line, no_line_collide);
    if (data.size() < 4) {
        std::fprintf(stderr, "avoid_train: too few frames with a line\n");
        return 1;
    }

    const char* names[kA] = {"dRoundness", "dCompactness", "dConvexity", "dPhi", "dContLength", "dMeanLength",
                             "dsrRow21", "dsrColumn21", "dicRow", "dicColumn", "dicRadius"};
    if (!arff_path.empty()) {
        std::FILE* f = std::fopen(arff_path.c_str(), "w");
        if (!f) {
            std::fprintf(stderr, "avoid_train: cannot write %s\n", arff_path.c_str());
            return 1;
        }
        std::fprintf(f, "@relation avoid-sim\n");
        for (const char* nm : names) std::fprintf(f, "@attribute %s numeric\n", nm);
        std::fprintf(f, "@attribute collision {0,1}\n@data\n");
        for (const Sample& smp : data) {
            for (int a = 0; a < kA; ++a) std::fprintf(f, "%.6g,", smp.x[a]);
            std::fprintf(f, "%d\n", smp.cls);
        }
        std::fclose(f);
    }

    if (!test_path.empty()) {
        behaviors::J48Tree model;
        if (!model.load(test_path.c_str(), behaviors::line_feature_schema(), err)) {
            std::fprintf(stderr, "%s\n", err.c_str());
            return 2;
        }
        const auto [tp, fn, fp, tn] = score(model, data);
        std::printf("%s on %zu frames with a line: collisions caught %ld/%ld (%.1f%%), false collisions %ld/%ld (%.1f%%)\n",
                    test_path.c_str(), data.size(), tp, tp + fn, tp + fn ? 100.0 * tp / (tp + fn) : 0.0, fp, fp + tn,
                    fp + tn ? 100.0 * fp / (fp + tn) : 0.0);
        return 0;
    }
    Learner L;
    L.min_leaf = min_leaf;
    L.cf = cf;
    std::vector<const Sample*> all;
    for (const Sample& smp : data) all.push_back(&smp);
    std::unique_ptr<Node> root = L.grow(all);
    L.prune(*root);
    int leaves = 0, size = 0;
    count(*root, leaves, size);

    std::string text;
    char head[512];
    std::snprintf(head, sizeof head,
                  "Avoid model for the simulated field, made by build/x86_64/bin/avoid_train --config %s --paths %d\n"
                  "--seed %u --collide-cm %g --step-cm %g --min-leaf %d --cf %g: %zu frames with a wall line\n"
                  "(%ld collisions: less than %g cm of straight travel left). Classes 1 = collision, 0 = none.\n\n",
                  config, paths, seed, collide_cm, step_cm, min_leaf, cf, data.size(), pos, collide_cm);
    text += head;
    text += "J48 pruned tree\n------------------\n\n";
    if (root->attr < 0)
        leaf_text(*root, text);
    else
        print(*root, 0, names, text);
    char tail[128];
    std::snprintf(tail, sizeof tail, "\nNumber of Leaves  : \t%d\n\nSize of the tree : \t%d\n", leaves, size);
    text += tail;

    // Check the written model with the firmware's own reader, and its accuracy on the data.
    behaviors::J48Tree tree;
    if (!tree.parse(text.c_str(), "avoid_train", behaviors::line_feature_schema(), err)) {
        std::fprintf(stderr, "avoid_train: the firmware's reader refuses the tree: %s\n", err.c_str());
        std::fputs(text.c_str(), stderr);
        return 1;
    }
    const auto [tp, fn, fp, tn] = score(tree, data);
    std::fprintf(stderr, "avoid_train: %d leaves, size %d; on the training frames: collisions caught %ld/%ld, false %ld/%ld\n",
                 leaves, size, tp, tp + fn, fp, fp + tn);
    if (out_path.empty()) {
        std::fputs(text.c_str(), stdout);
    } else {
        std::FILE* f = std::fopen(out_path.c_str(), "w");
        if (!f || std::fputs(text.c_str(), f) < 0 || std::fclose(f) != 0) {
            std::fprintf(stderr, "avoid_train: cannot write %s\n", out_path.c_str());
            return 1;
        }
    }
    return 0;
}
