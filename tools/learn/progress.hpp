// A one-line progress bar on stderr for cross-validation and long training; silent when stderr
// is not a terminal or when the user asked for --no-progress.
#pragma once
#include <chrono>
#include <string>

namespace learn {

class Progress {
public:
    // enabled: the user's choice (false with --no-progress); a non-terminal stderr disables it too.
    Progress(std::string what, int total, bool enabled);
    ~Progress();
    void update(int done);
    bool active() const { return active_; }

private:
    std::string what_;
    int total_;
    bool active_;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace learn
