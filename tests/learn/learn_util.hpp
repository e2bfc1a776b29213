// Helpers of the learner tests: files of the repository (tests run from its root), the tools
// next to the test binary, and Weka's output with the lines that depend on the clock removed.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "tools/learn/dataset.hpp"

namespace learn_test {

inline std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// build/<arch>/tests/test_learn -> build/<arch>/bin/NAME
inline std::string tool(const std::string& name) {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    std::string p(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    p = p.substr(0, p.rfind('/'));
    p = p.substr(0, p.rfind('/'));
    return p + "/bin/" + name;
}

struct Outcome {
    int status = -1;
    std::string out;
};

inline Outcome run(const std::string& cmd) {
    Outcome r;
    std::FILE* f = popen((cmd + " 2>&1").c_str(), "r");
    if (!f) return r;
    char buf[4096];
    std::size_t k;
    while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) r.out.append(buf, k);
    const int st = pclose(f);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return r;
}

// Weka's (or our) J48 output without the two "Time taken" lines and without our closing
// per-fold section, which Weka does not print.
inline std::string without_clock(const std::string& text) {
    std::istringstream in(text);
    std::string out, line;
    while (std::getline(in, line)) {
        if (line.rfind("=== Accuracy across", 0) == 0) break;
        if (line.rfind("Time taken", 0) == 0) continue;
        out += line + "\n";
    }
    return out;
}

inline learn::Dataset load(const std::string& path, const std::string& cls = "") {
    learn::Dataset d;
    std::string err;
    if (!learn::read_dataset(path, cls, d, err)) std::fprintf(stderr, "%s\n", err.c_str());
    return d;
}

}  // namespace learn_test
