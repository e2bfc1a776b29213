// Progress bar; see progress.hpp.
#include "tools/learn/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace learn {

Progress::Progress(std::string what, int total, bool enabled)
    : what_(std::move(what)), total_(total > 0 ? total : 1), active_(enabled && isatty(2) == 1),
      start_(std::chrono::steady_clock::now()) {
    update(0);
}

Progress::~Progress() {
    if (active_) std::fprintf(stderr, "\r\033[K");
}

void Progress::update(int done) {
    if (!active_) return;
    constexpr int kWidth = 30;
    const int filled = done * kWidth / total_;
    char bar[kWidth + 1];
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = '\0';
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r%s [%s] %d/%d %.1fs", what_.c_str(), bar, done, total_, s);
    std::fflush(stderr);
}

}  // namespace learn
