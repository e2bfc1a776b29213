// C4.5 training time (J48 -C 0.25 -M 2 on Weka's segment-challenge and soybean data, median of
// repetitions) and, when Weka is installed (`apt-get install weka`), Weka's own J48 build time on
// the same files in the same run ("Time taken to build model", median of 3 JVM runs), as a
// ratio. Ends with `bench:` lines.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tools/learn/c45.hpp"
#include "tools/learn/dataset.hpp"
#include "tools/learn/folds.hpp"

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

double train_ms(const learn::Dataset& d, int reps) {
    std::vector<double> t;
    const std::vector<int> rows = learn::all_rows(d);
    for (int i = 0; i < reps; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        learn::J48 m;
        m.train(d, rows);
        t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (m.size() < 3) return -1;
    }
    return median(t);
}

const char* kWekaJar = "/usr/share/java/weka.jar";

// Weka's "Time taken to build model" for J48 on path, in ms; -1 without Weka.
double weka_ms(const std::string& path) {
    if (std::system((std::string("test -r ") + kWekaJar + " && command -v java >/dev/null").c_str()) != 0) return -1;
    std::vector<double> t;
    for (int i = 0; i < 3; ++i) {
        const std::string cmd = std::string("java -cp ") + kWekaJar + " weka.classifiers.trees.J48 -no-cv -t " + path + " 2>&1";
        std::FILE* f = popen(cmd.c_str(), "r");
        if (!f) return -1;
        char line[512];
        double s = -1;
        while (std::fgets(line, sizeof line, f))
            if (std::sscanf(line, "Time taken to build model: %lf seconds", &s) == 1) break;
        while (std::fgets(line, sizeof line, f)) {
        }
        pclose(f);
        if (s < 0) return -1;
        t.push_back(s * 1000);
    }
    return median(t);
}

}  // namespace

int main(int, char**) {
    struct Case {
        const char* name;
        const char* path;
    } cases[] = {{"segment", "tests/data/learn/segment-challenge.arff"}, {"soybean", "tests/data/learn/soybean.arff"}};
    std::vector<std::string> lines;
    double ours_sum = 0, weka_sum = 0;
    bool have_weka = true;
    for (const Case& c : cases) {
        learn::Dataset d;
        std::string err;
        if (!learn::read_dataset(c.path, "", d, err)) {
            std::fprintf(stderr, "%s (run from the repository root)\n", err.c_str());
            return 1;
        }
        const double ms = train_ms(d, 21);
        char b[160];
        std::snprintf(b, sizeof b, "bench: c45.train.%s %.3f ms", c.name, ms);
        lines.push_back(b);
        const double w = weka_ms(c.path);
        if (w < 0) {
            have_weka = false;
            continue;
        }
        std::snprintf(b, sizeof b, "bench: c45.weka_build.%s %.1f ms", c.name, w);
        lines.push_back(b);
        ours_sum += ms;
        weka_sum += w;
    }
    for (const std::string& l : lines) std::printf("%s\n", l.c_str());
    if (have_weka && ours_sum > 0) std::printf("bench: c45.over_weka %.1f x\n", weka_sum / ours_sum);
    else std::printf("bench: c45.over_weka skipped (Weka not installed: apt-get install weka)\n");
    return 0;
}
