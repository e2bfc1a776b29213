// Pioneer 2-DX sonar geometry, firing schedule and ray cast (see sonar.hpp, docs/p2os.md).
#include "hal/p2os/sonar.hpp"

#include <cmath>

namespace hal::p2os {

const SonarPose kP2dxSonarPose[kP2dxSonars] = {
    {69, 136, 90},     {114, 119, 50},   {148, 78, 30},    {166, 27, 10},
    {166, -27, -10},   {148, -78, -30},  {114, -119, -50}, {69, -136, -90},
    {-157, -136, -90}, {-203, -119, -130}, {-237, -78, -150}, {-255, -27, -170},
    {-255, 27, 170},   {-237, 78, 150},  {-203, 119, 130}, {-157, 136, 90},
};

double ray_range_mm(const SonarScene& s, double x, double y, double a, double max_mm) {
    const double dx = std::cos(a), dy = std::sin(a);
    double best = max_mm;
    for (int k = 0; k < s.n_segs; ++k) {
        const SonarScene::Seg& g = s.segs[k];
        const double ex = g.x1 - g.x0, ey = g.y1 - g.y0;
        const double den = dx * ey - dy * ex;
        if (std::fabs(den) < 1e-12) continue;  // parallel
        const double wx = g.x0 - x, wy = g.y0 - y;
        const double t = (wx * ey - wy * ex) / den;  // along the ray
        const double u = (wx * dy - wy * dx) / den;  // along the segment
        if (t >= 0 && u >= 0 && u <= 1 && t < best) best = t;
    }
    if (s.circle_r > 0) {
        const double fx = x - s.circle_x, fy = y - s.circle_y;
        const double b = fx * dx + fy * dy;
        const double c = fx * fx + fy * fy - s.circle_r * s.circle_r;
        const double disc = b * b - c;
        if (disc >= 0) {
            const double t = c <= 0 ? 0 : -b - std::sqrt(disc);  // inside: touching
            if (t >= 0 && t < best) best = t;
        }
    }
    return best;
}

double sonar_range_mm(const SonarScene& s, double x_mm, double y_mm, double theta_rad, int i) {
    const SonarPose& p = kP2dxSonarPose[i];
    const double c = std::cos(theta_rad), sn = std::sin(theta_rad);
    const double sx = x_mm + c * p.x_mm - sn * p.y_mm;
    const double sy = y_mm + sn * p.x_mm + c * p.y_mm;
    const double axis = theta_rad + p.heading_deg * M_PI / 180.0;
    constexpr int kRays = 7;
    double best = kSonarMaxRangeMm;
    for (int r = 0; r < kRays; ++r) {
        const double off = (-1.0 + 2.0 * r / (kRays - 1)) * kSonarHalfBeamDeg * M_PI / 180.0;
        const double d = ray_range_mm(s, sx, sy, axis + off, kSonarMaxRangeMm);
        if (d < best) best = d;
    }
    return best;
}

void SonarSchedule::set_enabled(std::uint8_t arrays) { enabled_ = arrays & 3; }

void SonarSchedule::set_polling(const std::uint8_t* seq, std::size_t n) {
    if (n == 0) {
        enabled_ = 0;
        return;
    }
    int len[2] = {0, 0};
    std::uint8_t next[2][kMaxSeq];
    for (std::size_t k = 0; k < n; ++k) {
        const int num = seq[k];
        if (num < 1 || num > kP2dxSonars) continue;  // arrays 3-4 are not fitted on a 2-DX
        const int a = (num - 1) / kSonarsPerArray;
        if (len[a] < kMaxSeq) next[a][len[a]++] = static_cast<std::uint8_t>(num - 1);
    }
    for (int a = 0; a < 2; ++a) {
        if (len[a] == 0) continue;  // only the arrays named get re-sequenced
        for (int k = 0; k < len[a]; ++k) seq_[a][k] = next[a][k];
        seq_len_[a] = len[a];
        pos_[a] = 0;
    }
}

void SonarSchedule::reset(Micros now_us) {
    pos_[0] = pos_[1] = 0;
    pending_ = 0;
    next_us_ = now_us + kSonarCycleUs;
}

void SonarSchedule::record(int i, double mm) {
    ++fired_;
    if (pending_ == kPending) {  // nobody took them (no SIP): keep the newest
        for (int k = 1; k < kPending; ++k) {
            pend_n_[k - 1] = pend_n_[k];
            pend_mm_[k - 1] = pend_mm_[k];
        }
        --pending_;
    }
    pend_n_[pending_] = static_cast<std::uint8_t>(i);
    pend_mm_[pending_] = static_cast<std::uint16_t>(std::lround(mm));
    ++pending_;
}

std::size_t SonarSchedule::take(std::uint8_t* number, std::uint16_t* range_mm, std::size_t cap) {
    // A disc fired twice since the last SIP is reported once, with its newest reading.
    std::size_t n = 0;
    for (int k = 0; k < pending_; ++k) {
        bool later = false;
        for (int j = k + 1; j < pending_; ++j) later = later || pend_n_[j] == pend_n_[k];
        if (later || n == cap) continue;
        number[n] = pend_n_[k];
        range_mm[n] = pend_mm_[k];
        ++n;
    }
    pending_ = 0;
    return n;
}

}  // namespace hal::p2os
