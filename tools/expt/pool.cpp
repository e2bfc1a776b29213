// The fork-and-pipe pool behind `experiments`.
#include "tools/expt/pool.hpp"

#include <poll.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>

namespace expt {

namespace {

[[noreturn]] void worker(const fw::Config& cfg, const std::vector<fw::TrialSpec>& specs, int* next_trial, int fd,
                         const std::function<void(const fw::TrialResult&)>& after_trial) {
    const int n = static_cast<int>(specs.size());
    auto r = std::make_unique<fw::TrialResult>();
    for (int i = __atomic_fetch_add(next_trial, 1, __ATOMIC_RELAXED); i < n;
         i = __atomic_fetch_add(next_trial, 1, __ATOMIC_RELAXED)) {
        fw::run_trial(cfg, specs[static_cast<std::size_t>(i)], *r);
        if (after_trial) after_trial(*r);
        const char* b = reinterpret_cast<const char*>(r.get());
        std::size_t left = sizeof(fw::TrialResult);
        while (left) {
            const ssize_t k = write(fd, b, left);
            if (k <= 0) _exit(1);
            b += k;
            left -= static_cast<std::size_t>(k);
        }
    }
    close(fd);
    _exit(0);
}

struct Inbox {
    std::unique_ptr<fw::TrialResult> r = std::make_unique<fw::TrialResult>();
    std::size_t got = 0;  // bytes of the current result read so far
    bool open = true;     // the worker has not closed its pipe yet
};

}  // namespace

bool run_pool(const fw::Config& cfg, const std::vector<fw::TrialSpec>& specs, int jobs, bool progress,
              const std::function<void(const fw::TrialResult&)>& after_trial, std::vector<fw::TrialResult>& results,
              std::string& error) {
    const int n = static_cast<int>(specs.size());
    results.assign(static_cast<std::size_t>(n), fw::TrialResult{});
    if (n == 0) return true;
    jobs = std::max(1, std::min(jobs, n));
    int* next_trial = static_cast<int*>(mmap(nullptr, sizeof(int), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
    if (next_trial == MAP_FAILED) return error = std::string("mmap: ") + std::strerror(errno), false;
    *next_trial = 0;
    std::fflush(nullptr);  // nothing buffered is written twice by the children
    std::vector<int> fds;
    std::vector<pid_t> pids;
    for (int w = 0; w < jobs; ++w) {
        int p[2];
        if (pipe(p) != 0) return error = std::string("pipe: ") + std::strerror(errno), false;
        const pid_t pid = fork();
        if (pid < 0) return error = std::string("fork: ") + std::strerror(errno), false;
        if (pid == 0) {
            close(p[0]);
            worker(cfg, specs, next_trial, p[1], after_trial);
        }
        close(p[1]);
        fds.push_back(p[0]);
        pids.push_back(pid);
    }
    // Read whichever worker has output (poll), so a worker is never held up by a slower one.
    std::vector<Inbox> inbox(static_cast<std::size_t>(jobs));
    int done = 0;
    bool ok = true;
    while (ok && done < n) {
        std::vector<pollfd> pfds;
        std::vector<int> who;
        for (int w = 0; w < jobs; ++w)
            if (inbox[static_cast<std::size_t>(w)].open) {
                pfds.push_back(pollfd{fds[static_cast<std::size_t>(w)], POLLIN, 0});
                who.push_back(w);
            }
        if (pfds.empty()) {
            error = "workers ended with " + std::to_string(done) + " of " + std::to_string(n) + " trials";
            ok = false;
            break;
        }
        if (poll(pfds.data(), pfds.size(), -1) < 0) {
            if (errno == EINTR) continue;
            error = std::string("poll: ") + std::strerror(errno);
            ok = false;
            break;
        }
        for (std::size_t k = 0; ok && k < pfds.size(); ++k) {
            if (!(pfds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            const int w = who[k];
            Inbox& in = inbox[static_cast<std::size_t>(w)];
            char* b = reinterpret_cast<char*>(in.r.get());
            const ssize_t got = read(pfds[k].fd, b + in.got, sizeof(fw::TrialResult) - in.got);
            if (got == 0 && in.got == 0) {  // finished: no more trials for it
                in.open = false;
                continue;
            }
            if (got <= 0) {
                error = "worker " + std::to_string(w) + " died";
                ok = false;
                break;
            }
            in.got += static_cast<std::size_t>(got);
            if (in.got < sizeof(fw::TrialResult)) continue;
            // The result's slot: its spec's place in this run (with --only or --shard that is not index - 1).
            int slot = -1;
            for (int i = 0; i < n && slot < 0; ++i)
                if (specs[static_cast<std::size_t>(i)].index == in.r->spec.index) slot = i;
            if (slot < 0) {
                error = "worker " + std::to_string(w) + " sent trial " + std::to_string(in.r->spec.index);
                ok = false;
                break;
            }
            results[static_cast<std::size_t>(slot)] = *in.r;
            in.got = 0;
            ++done;
            if (progress) {
                const int width = 40, fill = done * width / n;
                std::fprintf(stderr, "\r[%.*s%*s] %d/%d", fill, "########################################", width - fill, "",
                             done, n);
            }
        }
    }
    if (progress) std::fprintf(stderr, "\n");
    if (!ok)
        for (pid_t pid : pids) kill(pid, SIGTERM);
    for (pid_t pid : pids) waitpid(pid, nullptr, 0);
    for (int fd : fds) close(fd);
    munmap(next_trial, sizeof(int));
    return ok;
}

}  // namespace expt
