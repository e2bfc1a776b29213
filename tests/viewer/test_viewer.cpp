// The live viewer as a user sees it: run under Xvfb (a real X server, no screen), the screen read
// back with xwd, and the window must show the perception image's colours where the viewer says
// the objects are (ball red, goal blue) and the camera frame beside it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "tools/viewer/view.hpp"

#include "tests/process.hpp"

namespace {

// An X window dump (xwd's format: big-endian header, colour map, then Z-pixmap rows) as BGR.
cv::Mat read_xwd(const std::string& path, std::string& err) {
    std::ifstream in(path, std::ios::binary);
    std::vector<unsigned char> d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto u32 = [&](std::size_t i) {
        return static_cast<std::uint32_t>(d[4 * i]) << 24 | static_cast<std::uint32_t>(d[4 * i + 1]) << 16 |
               static_cast<std::uint32_t>(d[4 * i + 2]) << 8 | d[4 * i + 3];
    };
    if (d.size() < 100) {
        err = path + ": " + std::to_string(d.size()) + " bytes, no XWD header";
        return {};
    }
    const std::uint32_t header = u32(0), format = u32(2), w = u32(4), h = u32(5), order = u32(7), bpp = u32(11),
                        bpl = u32(12), rmask = u32(14), gmask = u32(15), bmask = u32(16), ncolors = u32(19);
    const std::size_t at = header + 12u * ncolors;
    // 32 or 24 bits a pixel (Xvfb's depth-24 screen dumps packed 3-byte pixels, rows padded).
    const std::uint32_t bytes = bpp == 32 ? 4 : bpp == 24 ? 3 : 0;
    if (format != 2 || bytes == 0 || d.size() < at + static_cast<std::size_t>(bpl) * h) {
        err = path + ": not a 24/32-bit Z-pixmap dump of the expected size";
        return {};
    }
    auto shift = [](std::uint32_t m) { int s = 0; while (m && !(m & 1)) { m >>= 1; ++s; } return s; };
    cv::Mat m(static_cast<int>(h), static_cast<int>(w), CV_8UC3);
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            const unsigned char* p = d.data() + at + static_cast<std::size_t>(y) * bpl + bytes * x;
            std::uint32_t v = 0;
            for (std::uint32_t i = 0; i < bytes; ++i)
                v |= static_cast<std::uint32_t>(p[i]) << (8 * (order == 0 ? i : bytes - 1 - i));
            m.at<cv::Vec3b>(static_cast<int>(y), static_cast<int>(x)) =
                cv::Vec3b(static_cast<unsigned char>((v & bmask) >> shift(bmask)), static_cast<unsigned char>((v & gmask) >> shift(gmask)),
                          static_cast<unsigned char>((v & rmask) >> shift(rmask)));
        }
    return m;
}

// Where the viewer's own picture sits on the screen: the offset at which they agree.
bool find_window(const cv::Mat& screen, const cv::Mat& canvas, cv::Point& at) {
    for (int dy = 0; dy <= screen.rows - canvas.rows; ++dy)
        for (int dx = 0; dx <= screen.cols - canvas.cols; ++dx) {
            int same = 0;
            for (int k = 0; k < 64; ++k) {
                const int x = (k * 131) % canvas.cols, y = (k * 71) % canvas.rows;
                same += screen.at<cv::Vec3b>(dy + y, dx + x) == canvas.at<cv::Vec3b>(y, x);
            }
            if (same >= 60) {
                at = cv::Point(dx, dy);
                return true;
            }
        }
    return false;
}

TEST(Viewer, UnderXvfbTheWindowShowsThePerceptionColours) {
    const std::string b = build_dir();
    char dir[] = "/tmp/test_viewer_XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    const std::string d = dir;
    // Thesis trial 14: ball ahead, goal behind it. The viewer runs 12 cycles, says it holds, the
    // screen is dumped, the viewer exits after its hold.
    const std::string cmd =
        "ASAN_OPTIONS=detect_leaks=0 xvfb-run -a -s '-screen 0 1600x1000x24' sh -c '" + b +
        "/bin/viewer --only 14 --cycles 12 --hold 3 --save " + d + "/canvas.png > " + d +
        "/out.txt 2>&1 & pid=$!; i=0; while [ $i -lt 300 ] && ! grep -q holding " + d +
        "/out.txt; do sleep 0.1; i=$((i+1)); done; sleep 0.5; xwd -root -silent > " + d + "/screen.xwd; wait $pid'";
    const ProcessResult r = run_process(cmd);
    const int st = r.status;
    const std::string& log = r.out;
    std::ifstream o(d + "/out.txt");
    std::stringstream out;
    out << o.rdbuf();
    ASSERT_EQ(st, 0) << log << out.str();
    ASSERT_NE(out.str().find("holding"), std::string::npos) << out.str();

    // The objects' work-image centroids, from the viewer's last line.
    float bx = 0, by = 0, gx = 0, gy = 0;
    const std::size_t at = out.str().find("ball +");
    ASSERT_NE(at, std::string::npos) << "the ball must be seen: " << out.str();
    ASSERT_EQ(std::sscanf(out.str().c_str() + at, "ball + %*f deg %*f cm (%f,%f) goal + %*f deg (%f,%f)", &bx, &by, &gx, &gy), 4)
        << out.str();

    std::string err;
    const cv::Mat screen = read_xwd(d + "/screen.xwd", err);
    ASSERT_FALSE(screen.empty()) << err;
    cv::imwrite(d + "/screen.png", screen);  // for a look by eye
    const cv::Mat canvas = cv::imread(d + "/canvas.png");
    ASSERT_FALSE(canvas.empty());
    cv::Point win;
    ASSERT_TRUE(find_window(screen, canvas, win)) << "the viewer's picture is not on the screen: " << d << "/screen.png";

    auto px = [&](cv::Point p) { return screen.at<cv::Vec3b>(win.y + p.y, win.x + p.x); };
    // The perception image: red at the ball, blue at the goal (BGR order).
    const cv::Point ball = tools::perception_point(bx, by, 80), goal = tools::perception_point(gx, gy, 80);
    const cv::Vec3b red = px(ball + cv::Point(4, 4)), blue = px(goal + cv::Point(4, 4));  // beside the centroid cross
    EXPECT_EQ(red, cv::Vec3b(0, 0, 255)) << "at the ball " << ball << " in " << d << "/screen.png";
    EXPECT_EQ(blue, cv::Vec3b(255, 0, 0)) << "at the goal " << goal << " in " << d << "/screen.png";
    // Where nothing was found, the perception image is black.
    EXPECT_EQ(px(cv::Point(tools::kPanelW + 10 + 5, tools::kPanelH - 5)), cv::Vec3b(0, 0, 0));
    // The camera frame at the same place shows the orange ball: red above green and blue.
    const cv::Point cam = ball - cv::Point(tools::kPanelW + 10, 0) + cv::Point(4, 4);
    const cv::Vec3b c = px(cam);
    EXPECT_GT(c[2], c[1] + 40) << "camera pixel at the ball";
    EXPECT_GT(c[2], c[0] + 40) << "camera pixel at the ball";
}

}  // namespace
