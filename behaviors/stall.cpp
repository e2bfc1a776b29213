// The stall rules: wheel stall reports and an image that stopped moving.
#include "behaviors/stall.hpp"

#include <cmath>
#include <cstdlib>

namespace behaviors {

void StallRules::reset() {
    stalled_since_us_ = -1;
    prev_ball_ = prev_goal_ = prev_line_ = vision::ObjectObservation{};
    prev_valid_ = false;
    static_since_us_ = -1;
    visual_stalls_ = 0;
}

bool StallRules::image_static(const vision::Percept& p, bool ball_held, const StallConfig& cfg) const {
    if (!prev_valid_) return false;
    int compared = 0;
    auto same = [&](const vision::ObjectObservation& a, const vision::ObjectObservation& b, bool skip) {
        if (a.seen != b.seen) return false;
        if (!a.seen || skip) return true;
        ++compared;
        const float da = std::fabs(static_cast<float>(a.area_px - b.area_px));
        const float lim = cfg.visual_stall_area_frac * static_cast<float>(b.area_px > 0 ? b.area_px : 1);
        return std::fabs(a.cx - b.cx) <= cfg.visual_stall_px && std::fabs(a.cy - b.cy) <= cfg.visual_stall_px &&
               (da <= lim || da <= 1.0f);
    };
    const bool ok = same(p.ball, prev_ball_, ball_held) && same(p.goal, prev_goal_, false) &&
                    same(p.line, prev_line_, false);
    return ok && compared > 0;
}

bool StallRules::update(const vision::Percept& p, bool base_stalled, bool ball_held, const MotionCommand& last,
                        const MotionCommand& wanted, std::int64_t last_step_us, std::int64_t now_us,
                        const StallConfig& cfg) {
    // Wheel stalls while commanded to move: how long they have lasted.
    const bool moving = last.trans_mm_s != 0 || last.rot_deg_s != 0;
    if (base_stalled && moving && cfg.stall_escape_after_us > 0) {
        if (stalled_since_us_ < 0) stalled_since_us_ = now_us;
    } else {
        stalled_since_us_ = -1;
    }
    bool due = stalled_since_us_ >= 0 && now_us - stalled_since_us_ >= cfg.stall_escape_after_us;
    // The camera's view of it: commanded to move, and nothing in view moves.
    const bool commanded = std::abs(wanted.rot_deg_s) >= 5 || std::abs(wanted.trans_mm_s) >= 30;
    if (cfg.visual_stall_us > 0 && commanded && image_static(p, ball_held, cfg)) {
        if (static_since_us_ < 0) static_since_us_ = last_step_us;  // unchanged since then
        if (now_us - static_since_us_ >= cfg.visual_stall_us) {
            if (!due) ++visual_stalls_;
            due = true;
        }
    } else {
        static_since_us_ = -1;
    }
    // The comparison frame is the first of the still run, not the previous frame: backing away
    // from a wall moves its line by under a pixel a frame, which is no stall.
    if (static_since_us_ < 0 || due) {
        prev_ball_ = p.ball;
        prev_goal_ = p.goal;
        prev_line_ = p.line;
        prev_valid_ = true;
    }
    if (due) {
        stalled_since_us_ = -1;
        static_since_us_ = -1;
    }
    return due;
}

}  // namespace behaviors
