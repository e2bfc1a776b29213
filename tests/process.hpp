// Running the project's own binaries from a test: where they are (build/<arch>/bin beside the
// test's build/<arch>/tests) and a command's exit status and output (stdout and stderr).
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

// build/<arch>/tests/test_X -> build/<arch>
inline std::string build_dir() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return ".";
    std::string p(buf, static_cast<std::size_t>(n));
    p = p.substr(0, p.rfind('/'));
    return p.substr(0, p.rfind('/'));
}

// build/<arch>/tests/test_X -> build/<arch>/bin
inline std::string bin_dir() { return build_dir() + "/bin"; }

struct ProcessResult {
    int status = -1;  // the exit status, or 128 + the signal that ended it
    std::string out;  // stdout and stderr
};

inline ProcessResult run_process(const std::string& cmd) {
    ProcessResult r;
    std::FILE* f = popen((cmd + " 2>&1").c_str(), "r");
    if (!f) return r;
    char buf[4096];
    std::size_t k;
    while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) r.out.append(buf, k);
    const int st = pclose(f);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return r;
}
