// Drawing one ViewState (see view.hpp).
#include "tools/viewer/view.hpp"

#include <opencv2/imgproc.hpp>

#include <cstdio>

#include "vision/regions.hpp"

namespace tools {

namespace {

const cv::Scalar kWhite(255, 255, 255), kGrey(150, 150, 150), kRed(0, 0, 255), kBlue(255, 0, 0), kYellow(0, 255, 255);

void text(cv::Mat& m, const std::string& s, int x, int y, const cv::Scalar& c = kWhite, double size = 0.5) {
    cv::putText(m, s, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, size, c, 1, cv::LINE_AA);
}

void draw_frame(const ViewState& s, cv::Mat roi) {
    if (!s.have_frame) {
        roi.setTo(cv::Scalar(40, 40, 40));
        text(roi, "no frame", 10, 30, kGrey);
        return;
    }
    cv::Mat small(s.frame.height, s.frame.width, CV_8UC3);
    for (int y = 0; y < s.frame.height; ++y)
        for (int x = 0; x < s.frame.width; ++x) {
            const vision::Rgb8 p = s.frame.at(x, y);
            small.at<cv::Vec3b>(y, x) = cv::Vec3b(p.b, p.g, p.r);
        }
    cv::resize(small, roi, roi.size(), 0, 0, cv::INTER_NEAREST);
}

void draw_perception(const ViewState& s, cv::Mat roi) {
    roi.setTo(cv::Scalar(0, 0, 0));
    if (!s.have_map) {
        text(roi, "no perception", 10, 30, kGrey);
        return;
    }
    const int w = s.class_map.width, h = s.class_map.height;
    cv::Mat small(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
    const cv::Vec3b colours[3] = {{0, 0, 255}, {255, 0, 0}, {0, 255, 255}};  // BGR: red, blue, yellow
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int c = vision::resolve_class_bit(s.class_map.at(x, y));
            if (c >= 0 && c < 3) small.at<cv::Vec3b>(y, x) = colours[c];
        }
    cv::resize(small, roi, roi.size(), 0, 0, cv::INTER_NEAREST);
    const double k = static_cast<double>(roi.cols) / w;
    const vision::ObjectObservation* objs[3] = {&s.percept.ball, &s.percept.goal, &s.percept.line};
    for (const vision::ObjectObservation* o : objs) {
        if (!o->seen) continue;
        cv::rectangle(roi, cv::Point(static_cast<int>(o->x0 * k), static_cast<int>(o->y0 * k)),
                      cv::Point(static_cast<int>((o->x1 + 1) * k) - 1, static_cast<int>((o->y1 + 1) * k) - 1), kWhite, 1);
        cv::drawMarker(roi, cv::Point(static_cast<int>((o->cx + 0.5) * k), static_cast<int>((o->cy + 0.5) * k)), kWhite,
                       cv::MARKER_CROSS, 10, 1);
    }
}

std::string object_line(const char* name, const vision::ObjectObservation& o) {
    char b[128];
    if (!o.seen)
        std::snprintf(b, sizeof b, "%-5s -", name);
    else if (o.range_ok)
        std::snprintf(b, sizeof b, "%-5s %+6.1f deg %6.1f cm  area %4d px", name, o.bearing_deg, o.distance_cm, o.area_px);
    else
        std::snprintf(b, sizeof b, "%-5s %+6.1f deg   (no range) area %4d px", name, o.bearing_deg, o.area_px);
    return b;
}

void draw_text(const ViewState& s, cv::Mat roi) {
    roi.setTo(cv::Scalar(30, 30, 30));
    char b[160];
    std::snprintf(b, sizeof b, "cycle %llu  t %.3f s   %s%s%s", static_cast<unsigned long long>(s.cycle),
                  static_cast<double>(s.t_us) * 1e-6, s.source.c_str(), s.status.empty() ? "" : "   ", s.status.c_str());
    text(roi, b, 10, 22);
    text(roi, object_line("ball", s.percept.ball), 10, 50, kRed);
    text(roi, object_line("goal", s.percept.goal), 10, 74, cv::Scalar(255, 120, 80));
    std::string line = object_line("line", s.percept.line);
    if (s.percept.line_seen) {
        std::snprintf(b, sizeof b, "  row %.1f", s.percept.line_features.ic_row);
        line += b;
    }
    text(roi, line, 10, 98, kYellow);
    std::snprintf(b, sizeof b, "%s   v %d mm/s   w %d deg/s", behaviors::behaviour_name(s.active), s.trans_mm_s, s.rot_deg_s);
    text(roi, b, 10, 130, kWhite, 0.6);
    text(roi, "space pause  n step  s save PNG  q quit", 10, kTextH - 12, kGrey, 0.45);
    // Stage times, right column, against their budgets (fixed columns: the font is proportional).
    const int x0 = kPanelW + 20;
    text(roi, "stage", x0, 22, kGrey);
    text(roi, "us", x0 + 130, 22, kGrey);
    text(roi, "budget", x0 + 200, 22, kGrey);
    for (int i = 0; i < s.stages && i < ViewState::kMaxStages; ++i) {
        const int y = 46 + 22 * i;
        const bool ran = s.stage_us[i] != UINT32_MAX;
        text(roi, s.stage_name[i], x0, y);
        std::snprintf(b, sizeof b, "%u", s.stage_us[i]);
        text(roi, ran ? b : "-", x0 + 130, y, ran && s.stage_us[i] > s.budget_us[i] ? kRed : kWhite);
        std::snprintf(b, sizeof b, "%u", s.budget_us[i]);
        text(roi, b, x0 + 200, y, kGrey);
    }
}

}  // namespace

cv::Point perception_point(float work_x, float work_y, int work_w) {
    const double k = static_cast<double>(kPanelW) / work_w;
    return cv::Point(kPanelW + 10 + static_cast<int>((work_x + 0.5) * k), static_cast<int>((work_y + 0.5) * k));
}

void draw_view(const ViewState& s, cv::Mat& canvas) {
    canvas.create(kCanvasH, kCanvasW, CV_8UC3);
    canvas.setTo(cv::Scalar(20, 20, 20));
    draw_frame(s, canvas(cv::Rect(0, 0, kPanelW, kPanelH)));
    draw_perception(s, canvas(cv::Rect(kPanelW + 10, 0, kPanelW, kPanelH)));
    draw_text(s, canvas(cv::Rect(0, kPanelH, kCanvasW, kTextH)));
}

}  // namespace tools
