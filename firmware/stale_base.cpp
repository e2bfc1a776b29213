// Stale-report detection for the actuate stage.
#include "firmware/stale_base.hpp"

#include <cstdlib>

namespace fw {

bool StaleBase::update(const hal::BaseState& s, hal::Micros now_us) {
    if (!s.link_ok) {  // a link that is down is the driver's business (link_down), not staleness
        have_ = false;
        stale_ = false;
        return false;
    }
    // Turning = at least 20 mm/s on a wheel: 20 mm (or 0.4 deg of heading) in a second is far
    // above one odometry count, and encoder jitter of a wheel at rest stays below it.
    constexpr std::int32_t kTurningMmS = 20;
    const bool wheels_turning = std::abs(s.left_mm_s) >= kTurningMmS || std::abs(s.right_mm_s) >= kTurningMmS;
    const bool pose_changed = s.x_mm != x_mm_ || s.y_mm != y_mm_ || s.theta_rad != th_;
    if (!have_) {
        have_ = true;
        report_t_us_ = s.t_us;
        report_since_us_ = now_us;
        pose_since_us_ = now_us;
    } else {
        if (s.t_us != report_t_us_) {
            report_t_us_ = s.t_us;
            report_since_us_ = now_us;
        }
        if (pose_changed || !wheels_turning) pose_since_us_ = now_us;
    }
    x_mm_ = s.x_mm;
    y_mm_ = s.y_mm;
    th_ = s.theta_rad;
    const bool now_stale = now_us - report_since_us_ > timeout_us_ || now_us - pose_since_us_ > timeout_us_;
    if (now_stale && !stale_) ++episodes_;
    stale_ = now_stale;
    return stale_;
}

}  // namespace fw
