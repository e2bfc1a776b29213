// The same trial through the LD_PRELOAD shim: tools/sim_v4l2 renders the simulated field into a
// frame feed, the fake device in the shim serves it through the real libc open/ioctl/mmap/poll,
// and the printed row must be `experiments --only K`'s within the capture latency's effect. The
// grabber's stamps carry the render's age; what differs from the sim source's capture time is
// the real time between the feed's write and the dequeue (microseconds on an idle machine, when
// the rows come out identical; more under load, which can shift a decision by a cycle). So: the
// same outcome, the duration within a few cycles' worth, every frame through the grabber, and
// the capture times within a period of the render's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tests/process.hpp"

namespace {

// The row of trial k ("14    (11,9,1) ...") in a program's output.
std::string row(const std::string& out, int k) {
    const std::string head = std::to_string(k) + " ";
    std::size_t at = 0;
    while (at < out.size()) {
        const std::size_t end = out.find('\n', at);
        const std::string line = out.substr(at, end == std::string::npos ? std::string::npos : end - at);
        if (line.compare(0, head.size(), head) == 0 && line.find('(') != std::string::npos) return line;
        if (end == std::string::npos) break;
        at = end + 1;
    }
    return "";
}

TEST(V4l2ShimTrial, RowEqualsTheSimSources) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "the shim is not built with the sanitizer runtime, which must load first";
#endif
    const std::string b = build_dir();
    const std::string shim = b + "/lib/libfakev4l2.so";
    ASSERT_EQ(access(shim.c_str(), R_OK), 0) << shim << " missing: make v4l2-shim";
    char feed[] = "/tmp/test_shim_trial_XXXXXX";
    const int fd = mkstemp(feed);
    ASSERT_GE(fd, 0);
    close(fd);
    for (int k : {3, 14}) {
        const ProcessResult r1 = run_process("LD_PRELOAD=" + shim + " FAKE_V4L2_FEED=" + feed + " " + b +
                                             "/bin/sim_v4l2 --feed " + feed + " --only " + std::to_string(k));
        const ProcessResult r2 = run_process(
            b + "/bin/experiments --thesis --config config/soccer.ini --no-pictures --only " + std::to_string(k));
        const std::string &via = r1.out, &sim = r2.out;
        ASSERT_EQ(r1.status, 0) << via;
        ASSERT_EQ(r2.status, 0) << sim;
        const std::string a = row(via, k), e = row(sim, k);
        ASSERT_NE(e, "") << sim;
        ASSERT_NE(a, "") << via;
        // Columns: trial, config, six behaviours' seconds, duration, outcome.
        const std::string outcome_a = a.substr(a.rfind(' ') + 1), outcome_e = e.substr(e.rfind(' ') + 1);
        EXPECT_EQ(outcome_a, outcome_e) << a << "\n" << e;
        const std::string head_a = a.substr(0, a.rfind(' ')), head_e = e.substr(0, e.rfind(' '));
        const double dur_a = std::atof(head_a.substr(head_a.find_last_not_of(' ', head_a.size() - 1) - 8).c_str());
        const double dur_e = std::atof(head_e.substr(head_e.find_last_not_of(' ', head_e.size() - 1) - 8).c_str());
        EXPECT_GT(dur_e, 1.0) << e;
        EXPECT_NEAR(dur_a, dur_e, 0.25 * dur_e + 1.0) << a << "\n" << e;
        if (a == e) std::printf("trial %d: the row through the shim is the sim source's, character for character\n", k);
        // Every frame came through the grabber, none dropped, and its time is the render's.
        EXPECT_NE(via.find(" dropped=0 "), std::string::npos) << via;
        EXPECT_EQ(via.find("frames_ok=0 "), std::string::npos) << via;
        long off = -1, frames = -1;
        const std::size_t at = via.find("by more than 1 ms in ");
        ASSERT_NE(at, std::string::npos) << via;
        ASSERT_EQ(std::sscanf(via.c_str() + at, "by more than 1 ms in %ld of %ld", &off, &frames), 2) << via;
        EXPECT_GT(frames, 50);
        EXPECT_LE(off * 20, frames) << via;  // at most 5% (a busy machine's preemptions)
    }
    unlink(feed);
}

}  // namespace
