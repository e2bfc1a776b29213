// tools/grab as a user runs it: frames from the simulated field with their label PNGs, which
// tools/calibrate takes as they are, and which replay plays back; a video replays at its rate.
#include <gtest/gtest.h>
#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/videoio.hpp>

#include "hal/replay/frame_reader.hpp"
#include "hal/replay/replay_source.hpp"
#include "tools/replay/opencv_replay.hpp"

namespace {

std::string build_dir() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    std::string p(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    p = p.substr(0, p.rfind('/'));
    return p.substr(0, p.rfind('/'));
}

std::string run(const std::string& cmd, int& status) {
    std::string out;
    std::FILE* f = popen((cmd + " 2>&1").c_str(), "r");
    char buf[4096];
    std::size_t k;
    while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, k);
    status = pclose(f);
    return out;
}

int count(const std::string& dir, const char* suffix) {
    int n = 0;
    DIR* d = opendir(dir.c_str());
    while (dirent* e = d ? readdir(d) : nullptr) {
        const std::string s = e->d_name;
        n += s.size() > std::strlen(suffix) && s.compare(s.size() - std::strlen(suffix), std::string::npos, suffix) == 0;
    }
    if (d) closedir(d);
    return n;
}

TEST(Grab, SimFramesWithLabelsCalibrateAndReplay) {
    const std::string b = build_dir();
    char tmpl[] = "/tmp/test_grab_XXXXXX";
    const std::string dir = mkdtemp(tmpl);
    int st = -1;
    std::string out = run(b + "/bin/grab --config config/soccer.ini --out " + dir + " -n 6", st);
    ASSERT_EQ(st, 0) << out;
    EXPECT_NE(out.find("grab: 6 frames from sim"), std::string::npos) << out;
    EXPECT_EQ(count(dir, "us.png"), 6);
    EXPECT_EQ(count(dir, "_labels.png"), 6);
    // calibrate reads the pairs as grab wrote them.
    const std::string f0 = dir + "/frame_000000_000000000000us.png", l0 = dir + "/frame_000000_labels.png";
    ASSERT_EQ(access(f0.c_str(), R_OK), 0) << out;
    out = run(b + "/bin/calibrate " + dir + "/cal.ini " + f0 + " " + l0 + " " + dir + "/frame_000003_*us.png " + dir +
                  "/frame_000003_labels.png",
              st);
    ASSERT_EQ(st, 0) << out;
    EXPECT_NE(out.find("ball"), std::string::npos) << out;
    // The directory replays (labels are not frames).
    tools::register_opencv_replay();
    std::string err;
    auto reader = hal::replay::open_reader(dir, err);
    ASSERT_TRUE(reader) << err;
    EXPECT_EQ(reader->describe(), "6 image files in " + dir);
}

TEST(Grab, VideoReplaysAtItsFrameRate) {
    char tmpl[] = "/tmp/test_video_XXXXXX";
    const std::string dir = mkdtemp(tmpl);
    const std::string path = dir + "/v.avi";
    {
        cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(320, 240));
        ASSERT_TRUE(w.isOpened());
        for (int i = 0; i < 30; ++i) w.write(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 8 * i)));  // red ramp
    }
    tools::register_opencv_replay();
    std::string err;
    auto reader = hal::replay::open_reader(path, err);
    ASSERT_TRUE(reader) << err;
    hal::replay::ReplaySource src(std::move(reader), 58824);
    hal::CameraFrame f;
    int frames = 0, last_r = -1;
    for (int c = 0; c < 40; ++c) {
        if (src.capture(f, c * 58824) != hal::CaptureStatus::ok) break;
        ++frames;
        EXPECT_EQ(f.image.width, 160);  // 320x240 box-filtered down
        EXPECT_GE(f.image.at(80, 60).r + 6, last_r) << c;  // the ramp only goes up (MJPEG is lossy)
        last_r = f.image.at(80, 60).r;
    }
    // 30 frames at 30 fps are one second: 17 cycles at 17 Hz, then the end.
    EXPECT_NEAR(frames, 17, 1);
    EXPECT_TRUE(src.finished());
    EXPECT_GT(src.counters().skipped, 10u);
}

}  // namespace
