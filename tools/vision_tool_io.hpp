// Shared by tools/perceive and tools/calibrate: read images as RGB, and the [vision] section of
// an INI file through inih and vision::set_vision_key (errors as FILE:LINE: message).
#pragma once
#include <ini.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "vision/config_text.hpp"

namespace tools {

struct IniState {
    vision::VisionConfig* cfg;
    const char* error = nullptr;
    std::string key;
};

inline int vision_ini_handler(void* user, const char* section, const char* name, const char* value) {
    IniState* st = static_cast<IniState*>(user);
    if (std::string(section) != "vision") return 1;  // other sections belong to the firmware
    if (!vision::set_vision_key(*st->cfg, name, value, &st->error)) {
        st->key = name;
        return 0;
    }
    return 1;
}

// Applies the [vision] keys of path to cfg. false with "path:line: key: message" in error.
inline bool load_vision_ini(const char* path, vision::VisionConfig& cfg, std::string& error) {
    IniState st;
    st.cfg = &cfg;
    const int r = ini_parse(path, vision_ini_handler, &st);
    if (r == 0) return true;
    if (r == -1) error = std::string(path) + ": cannot open";
    else if (r == -2) error = std::string(path) + ": out of memory";
    else error = std::string(path) + ":" + std::to_string(r) + ": " +
                 (st.error ? st.key + ": " + st.error : std::string("syntax error"));
    return false;
}

// 8-bit RGB image from a PNG/PPM/...; empty with error set when unreadable.
inline cv::Mat read_rgb(const char* path, std::string& error) {
    cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
    if (bgr.empty()) {
        error = std::string(path) + ": cannot read as an image";
        return bgr;
    }
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return rgb;
}

inline vision::View<const vision::Rgb8> as_view(const cv::Mat& rgb) {
    return vision::View<const vision::Rgb8>{reinterpret_cast<const vision::Rgb8*>(rgb.data), rgb.cols, rgb.rows,
                                            static_cast<int>(rgb.step / sizeof(vision::Rgb8))};
}

}  // namespace tools
