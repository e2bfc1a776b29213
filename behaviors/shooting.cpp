// Shooting: kick, brake, and the early release.
#include "behaviors/shooting.hpp"

#include <cmath>

namespace behaviors {

void Shooting::reset() {
    start_us_ = kick_end_us_ = end_us_ = -1;
    mm_s_ = 0;
    goal_cm_ = 0;
    long_ = false;
    short_shots_ = long_shots_ = 0;
}

void Shooting::start(std::int64_t now_us, float goal_cm, const ShootingConfig& cfg) {
    const bool long_shot = goal_cm > cfg.short_shot_max_goal_cm;
    start_us_ = now_us;
    kick_end_us_ = now_us + (long_shot ? cfg.long_shot_us : cfg.short_shot_us);
    end_us_ = kick_end_us_ + cfg.shot_brake_us;
    mm_s_ = long_shot ? cfg.long_shot_mm_s : cfg.short_shot_mm_s;
    goal_cm_ = goal_cm;
    long_ = long_shot;
    ++(long_shot ? long_shots_ : short_shots_);
}

void Shooting::update(std::int64_t now_us, bool goal_seen, float goal_cm, const ShootingConfig& cfg) {
    if (running(now_us) && now_us < kick_end_us_ && goal_seen && cfg.shot_release_fraction > 0 &&
        goal_cm <= cfg.shot_release_fraction * goal_cm_) {
        kick_end_us_ = now_us;
        end_us_ = now_us + cfg.shot_brake_us;
    }
}

void Shooting::interrupt(std::int64_t now_us) {
    if (running(now_us)) end_us_ = kick_end_us_ = now_us;
}

MotionCommand Shooting::command(std::int64_t now_us, const ShootingConfig& cfg) const {
    MotionCommand out;
    out.trans_mm_s = static_cast<std::int32_t>(std::lround(now_us < kick_end_us_ ? mm_s_ : cfg.shot_brake_mm_s));
    out.rot_deg_s = 0;
    return out;
}

}  // namespace behaviors
