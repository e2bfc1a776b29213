// Background load for timing measurements: stress-ng (Debian package stress-ng) started beside
// the firmware and stopped when it exits. cpu: a busy worker per online CPU; io: sync() workers
// plus a file writer; mem: memory workers touching 128 MB each (page faults, cache and TLB misses).
#pragma once
#include <sys/types.h>

#include <string>

namespace fw {

class LoadGenerator {
public:
    // kind: "cpu", "io" or "mem". false with a message when the kind is unknown or stress-ng is
    // not on PATH (apt-get install stress-ng). The child dies with this process.
    bool start(const std::string& kind, std::string& error);
    // For the command line, before anything starts.
    static bool valid_kind(const std::string& kind) { return kind == "cpu" || kind == "io" || kind == "mem"; }
    void stop();
    const std::string& command() const { return command_; }
    bool running() const { return pid_ > 0; }
    ~LoadGenerator() { stop(); }

private:
    pid_t pid_ = -1;
    std::string command_;
};

}  // namespace fw
