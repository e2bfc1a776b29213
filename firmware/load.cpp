// stress-ng as a child process: fork, PR_SET_PDEATHSIG, exec; SIGTERM and wait at the end.
#include "firmware/load.hpp"

#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <vector>

namespace fw {
namespace {
bool on_path(const char* prog) {
    const char* path = std::getenv("PATH");
    std::string p = path ? path : "/usr/bin:/bin";
    std::size_t start = 0;
    while (start <= p.size()) {
        const std::size_t colon = p.find(':', start);
        const std::string dir = p.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
        if (!dir.empty() && access((dir + "/" + prog).c_str(), X_OK) == 0) return true;
        if (colon == std::string::npos) break;
        start = colon + 1;
    }
    return false;
}
}  // namespace

bool LoadGenerator::start(const std::string& kind, std::string& error) {
    std::vector<std::string> args = {"stress-ng"};
    const std::string cpus = std::to_string(sysconf(_SC_NPROCESSORS_ONLN));
    if (kind == "cpu")
        args.insert(args.end(), {"--cpu", cpus});
    else if (kind == "io")
        args.insert(args.end(), {"--io", cpus, "--hdd", "1", "--hdd-bytes", "64M"});
    else if (kind == "mem")
        args.insert(args.end(), {"--vm", cpus, "--vm-bytes", "128M"});
    else {
        error = "--load " + kind + ": not one of cpu, io, mem";
        return false;
    }
    args.insert(args.end(), {"--temp-path", "/tmp", "--quiet"});
    if (!on_path("stress-ng")) {
        error = "--load " + kind + ": stress-ng not found on PATH (apt-get install stress-ng)";
        return false;
    }
    command_.clear();
    for (const std::string& a : args) command_ += (command_.empty() ? "" : " ") + a;
    const pid_t pid = fork();
    if (pid < 0) {
        error = std::string("--load: fork: ") + std::strerror(errno);
        return false;
    }
    if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        // The load must not inherit the firmware's real-time scheduling.
        sched_param sp{};
        sched_setscheduler(0, SCHED_OTHER, &sp);
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(&a[0]);
        argv.push_back(nullptr);
        execvp(argv[0], argv.data());
        _exit(127);
    }
    pid_ = pid;
    return true;
}

void LoadGenerator::stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    int st = 0;
    waitpid(pid_, &st, 0);
    pid_ = -1;
}

}  // namespace fw
