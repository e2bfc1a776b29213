// Snapshot of the simulated field: robot pose + ball position -> camera image, ground-truth
// labels and a top view, side by side in one PNG (OpenCV), for docs and for eyeballing renders.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tools/cli/args.hpp"
#include "hal/sim/cells.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "vision/classifier.hpp"

namespace {

void usage() {
    std::fprintf(stderr,
                 "usage: snapshot [--robot X,Y,DEG] [--ball X,Y] [--trial B,R,O] [--clean]\n"
                 "                [--seed N] [--frame K] [--out FILE.png] [--camera-out FILE.png]\n"
                 "  field frame: origin at the centre, x toward the goal (cm), y left, DEG CCW\n"
                 "  --trial B,R,O: place by experiment cells (ball 1-24, robot 1-9, orientation 1-4)\n"
                 "  --clean: no noise, drift, vignetting or chroma artefact\n");
}

bool parse_list(const char* s, double* v, int n) {
    char* end = nullptr;
    for (int i = 0; i < n; ++i) {
        v[i] = std::strtod(s, &end);
        if (end == s) return false;
        if (i + 1 < n) {
            if (*end != ',') return false;
            s = end + 1;
        }
    }
    return *end == 0;
}

cv::Mat to_mat(const vision::CaptureImage& im) {
    cv::Mat m(im.height, im.width, CV_8UC3);
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            const vision::Rgb8 p = im.at(x, y);
            m.at<cv::Vec3b>(y, x) = cv::Vec3b(p.b, p.g, p.r);
        }
    return m;
}

// Perception-image colours of the thesis: ball red, goal blue, line yellow.
cv::Mat labels_mat(const hal::sim::LabelImage& l) {
    cv::Mat m(l.height, l.width, CV_8UC3, cv::Scalar(40, 40, 40));
    for (int y = 0; y < l.height; ++y)
        for (int x = 0; x < l.width; ++x) {
            const std::uint8_t b = l.at(x, y);
            if (b & vision::kLine) m.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 230, 230);
            if (b & vision::kGoal) m.at<cv::Vec3b>(y, x) = cv::Vec3b(230, 60, 0);
            if (b & vision::kBall) m.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 0, 230);
        }
    return m;
}

cv::Mat top_view(const hal::sim::WorldConfig& wc, const vision::CameraModel& cm,
                 const hal::sim::SceneState& s, double scale) {
    const double X = wc.field.length_cm / 2, Y = wc.field.width_cm / 2, m = 12;
    const double D = wc.field.goal_depth_cm, G = wc.field.goal_width_cm / 2;
    const int w = static_cast<int>((2 * X + D + 2 * m) * scale), h = static_cast<int>((2 * Y + 2 * m) * scale);
    cv::Mat img(h, w, CV_8UC3, cv::Scalar(70, 70, 70));
    auto P = [&](double x, double y) {
        return cv::Point(static_cast<int>(std::lround((x + X + m) * scale)),
                         static_cast<int>(std::lround((Y - y + m) * scale)));
    };
    cv::rectangle(img, P(-X, Y), P(X, -Y), cv::Scalar(58, 118, 62), cv::FILLED);
    cv::rectangle(img, P(X, G), P(X + D, -G), cv::Scalar(214, 178, 0), cv::FILLED);
    cv::rectangle(img, P(X, G), P(X + D, -G), cv::Scalar(150, 110, 0), 2);
    cv::rectangle(img, P(-X, Y), P(X, -Y), cv::Scalar(148, 42, 118), 2);
    cv::line(img, P(X, G), P(X, -G), cv::Scalar(255, 255, 255), 1);
    const double c = std::cos(s.robot.theta_rad), sn = std::sin(s.robot.theta_rad);
    auto R = [&](double rx, double ry) {
        return P(s.robot.x_cm + c * rx - sn * ry, s.robot.y_cm + sn * rx + c * ry);
    };
    const hal::sim::RobotConfig& r = wc.robot;
    const double front = r.body_offset_cm + r.body_length_cm / 2, back = front - r.body_length_cm;
    const double hw = r.body_width_cm / 2;
    // Camera field of view on the floor (rays of the image corners).
    const double hf = cm.hfov_deg * M_PI / 360;
    cv::line(img, R(cm.mount_x_cm, 0), R(cm.mount_x_cm + 150 * std::cos(hf), 150 * std::sin(hf)),
             cv::Scalar(200, 200, 200), 1);
    cv::line(img, R(cm.mount_x_cm, 0), R(cm.mount_x_cm + 150 * std::cos(hf), -150 * std::sin(hf)),
             cv::Scalar(200, 200, 200), 1);
    cv::Point body[4] = {R(back, hw), R(front, hw), R(front, -hw), R(back, -hw)};
    cv::fillConvexPoly(img, body, 4, cv::Scalar(40, 40, 180));
    cv::polylines(img, std::vector<std::vector<cv::Point>>{{body, body + 4}}, true, cv::Scalar(0, 0, 0), 1);
    const double face = front + r.fork_pad_cm, tip = face + r.fork_length_cm;
    const double ya = r.fork_slot_cm / 2 + r.fork_thickness_cm / 2;
    const double bend = std::min(face + wc.ball.radius_cm, tip);
    for (double sy : {1.0, -1.0}) {
        cv::line(img, R(front, sy * ya), R(bend, sy * ya), cv::Scalar(20, 20, 20), 2);
        cv::line(img, R(bend, sy * ya), R(tip, sy * (ya + r.fork_flare_cm)), cv::Scalar(20, 20, 20), 2);
    }
    cv::line(img, R(face, -ya), R(face, ya), cv::Scalar(20, 20, 20), 2);
    cv::circle(img, R(cm.mount_x_cm, cm.mount_y_cm), 3, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::circle(img, P(s.ball_x_cm, s.ball_y_cm), static_cast<int>(wc.ball.radius_cm * scale),
               cv::Scalar(18, 105, 250), cv::FILLED);
    return img;
}

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    hal::sim::SimConfig cfg;
    double robot[3] = {-40, 0, 0}, ball[2] = {40, 0};
    int trial[3] = {0, 0, 0};
    bool clean = false;
    long frame = 0;
    std::string out = "snapshot.png", cam_out;
};

// The command line into `o`: kGoOn, or the exit code 2.
int parse_options(int argc, char** argv, Options& o) {
    hal::sim::SimConfig& cfg = o.cfg;
    for (int i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
        if (!std::strcmp(a, "--robot") && v) {
            if (!parse_list(v, o.robot, 3)) { std::fprintf(stderr, "snapshot: --robot wants X,Y,DEG, got '%s'\n", v); return 2; }
            ++i;
        } else if (!std::strcmp(a, "--ball") && v) {
            if (!parse_list(v, o.ball, 2)) { std::fprintf(stderr, "snapshot: --ball wants X,Y, got '%s'\n", v); return 2; }
            ++i;
        } else if (!std::strcmp(a, "--trial") && v) {
            double t[3];
            if (!parse_list(v, t, 3)) { std::fprintf(stderr, "snapshot: --trial wants B,R,O, got '%s'\n", v); return 2; }
            for (int k = 0; k < 3; ++k) o.trial[k] = static_cast<int>(t[k]);
            ++i;
        } else if (!std::strcmp(a, "--seed") && v) {
            if (!cli::int_arg("snapshot", "--seed", v, 0, 9223372036854775807LL, cfg.camera.seed)) return 2;
            cfg.world.seed = cfg.camera.seed;
            ++i;
        } else if (!std::strcmp(a, "--frame") && v) {
            if (!cli::int_arg("snapshot", "--frame", v, 0, 1000000000, o.frame)) return 2;
            ++i;
        } else if (!std::strcmp(a, "--out") && v) {
            o.out = v;
            ++i;
        } else if (!std::strcmp(a, "--camera-out") && v) {
            o.cam_out = v;
            ++i;
        } else if (!std::strcmp(a, "--clean")) {
            o.clean = true;
        } else {
            std::fprintf(stderr, "snapshot: unknown or incomplete argument '%s'\n", a);
            usage();
            return 2;
        }
    }
    if (o.clean) {
        cfg.camera.noise = cfg.camera.gain_drift = cfg.camera.vignetting = cfg.camera.yuyv_chroma = false;
    }
    return kGoOn;
}

// The robot and ball of --trial, or of --robot / --ball: false (printed) for a bad trial.
bool place(const Options& o, hal::sim::SceneState& s) {
    if (o.trial[0]) {
        hal::sim::InitialPoses p;
        char err[200];
        if (!hal::sim::initial_poses(hal::sim::Triplet{o.trial[0], o.trial[1], o.trial[2]}, o.cfg.world, p, err,
                                     sizeof err)) {
            std::fprintf(stderr, "snapshot: %s\n", err);
            return false;
        }
        s.robot = p.robot;
        s.ball_x_cm = p.ball_x_cm;
        s.ball_y_cm = p.ball_y_cm;
    } else {
        s.robot = hal::sim::Pose2{o.robot[0], o.robot[1], o.robot[2] * M_PI / 180};
        s.ball_x_cm = o.ball[0];
        s.ball_y_cm = o.ball[1];
    }
    return true;
}

// Camera, ground truth and top view side by side under their titles.
cv::Mat contact_sheet(const Options& o, const hal::sim::SceneState& s, const hal::CameraFrame& f,
                      const hal::sim::LabelImage& labels) {
    const int k = 3;
    cv::Mat camm, labm;
    cv::resize(to_mat(f.image), camm, cv::Size(), k, k, cv::INTER_NEAREST);
    cv::resize(labels_mat(labels), labm, cv::Size(), k, k, cv::INTER_NEAREST);
    cv::Mat top = top_view(o.cfg.world, o.cfg.camera.model, s, 1.6);
    const int H = std::max(camm.rows, top.rows);
    cv::Mat sheet(H + 24, camm.cols + labm.cols + top.cols + 16, CV_8UC3, cv::Scalar(255, 255, 255));
    camm.copyTo(sheet(cv::Rect(0, 24, camm.cols, camm.rows)));
    labm.copyTo(sheet(cv::Rect(camm.cols + 8, 24, labm.cols, labm.rows)));
    top.copyTo(sheet(cv::Rect(camm.cols + labm.cols + 16, 24, top.cols, top.rows)));
    char title[200];
    std::snprintf(title, sizeof title, "robot (%.0f, %.0f, %.0f deg)  ball (%.0f, %.0f)%s", s.robot.x_cm,
                  s.robot.y_cm, s.robot.theta_rad * 180 / M_PI, s.ball_x_cm, s.ball_y_cm,
                  o.clean ? "  clean" : "");
    cv::putText(sheet, "camera", cv::Point(4, 17), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1);
    cv::putText(sheet, "ground truth", cv::Point(camm.cols + 12, 17), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1);
    cv::putText(sheet, title, cv::Point(camm.cols + labm.cols + 20, 17), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0), 1);
    return sheet;
}

int run(const Options& o) {
    hal::sim::SceneState s;
    if (!place(o, s)) return 2;
    hal::sim::World world(o.cfg.world);
    hal::sim::SimCamera cam(world, o.cfg.camera);
    hal::CameraFrame f;
    hal::sim::LabelImage labels;
    cam.render_scene(s, o.frame, o.frame * o.cfg.camera.frame_period_us, f, &labels);
    if (!cv::imwrite(o.out, contact_sheet(o, s, f, labels))) {
        std::fprintf(stderr, "snapshot: cannot write %s\n", o.out.c_str());
        return 1;
    }
    if (!o.cam_out.empty() && !cv::imwrite(o.cam_out, to_mat(f.image))) {
        std::fprintf(stderr, "snapshot: cannot write %s\n", o.cam_out.c_str());
        return 1;
    }
    std::printf("snapshot: wrote %s\n", o.out.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
