// Finding ball and the search module it shares with finding goal.
#include "behaviors/finding_ball.hpp"

#include <cmath>

namespace behaviors {

SearchInput finding_ball_input(const Memory& m, const FindingBallConfig& cfg) {
    SearchInput in;
    in.side = m.ball.side;
    in.lateral = m.ball.lateral;
    in.rot_deg_s = cfg.ball_search_rot_deg_s;
    in.goal = false;
    in.target = &m.ball;
    return in;
}

void SearchModule::reset() {
    drawn_ = forced_ = Side::unknown;
    source_ = -1;
    since_us_ = wander_until_us_ = first_step_us_ = -1;
}

void SearchModule::command(const SearchInput& in, const Memory& m, const FindingBallConfig& cfg, float wall_side_deg,
                           SideRng& rng, std::int64_t now_us, MotionCommand& out) {
    const int source = in.goal ? 1 : 0;
    if (source != source_) {
        source_ = source;
        drawn_ = Side::unknown;
        forced_ = Side::unknown;
    }
    const Sighting& target = *in.target;
    const float rot_deg_s = in.rot_deg_s;
    if (cfg.search_wander_us > 0 && rot_deg_s > 0) {
        const auto circle_us = static_cast<std::int64_t>(360.0f / rot_deg_s * 1e6f) + cfg.search_wander_margin_us;
        const std::int64_t lost_since = target.last_seen_us >= 0 ? target.last_seen_us : first_step_us_;
        if (since_us_ < lost_since) since_us_ = lost_since;
        if (now_us >= wander_until_us_ && now_us - since_us_ >= circle_us) {
            wander_until_us_ = now_us + cfg.search_wander_us;
            since_us_ = wander_until_us_;
        }
        if (now_us < wander_until_us_) {
            out.trans_mm_s = static_cast<std::int32_t>(std::lround(cfg.search_wander_mm_s));
            out.rot_deg_s = 0;
            return;
        }
    }
    Side s = in.side == Side::centre ? in.lateral : in.side;
    if (forced_ != Side::unknown) s = forced_;
    if (s == Side::unknown || s == Side::centre) {
        if (drawn_ == Side::unknown && cfg.search_away_from_wall && m.wall.seen_now && m.wall.bearing_known &&
            std::fabs(m.wall.bearing_deg) > wall_side_deg)
            drawn_ = m.wall.bearing_deg > 0 ? Side::right : Side::left;
        if (drawn_ == Side::unknown) drawn_ = rng.next_side();
        s = drawn_;
    }
    out.trans_mm_s = 0;
    out.rot_deg_s = static_cast<std::int32_t>(std::lround((s == Side::left ? 1.0f : -1.0f) * rot_deg_s));
}

void SearchModule::after_arbitration(Behaviour winner, float avoid_rot_deg_s) {
    if (winner == Behaviour::avoiding) {
        if (avoid_rot_deg_s != 0) drawn_ = avoid_rot_deg_s > 0 ? Side::left : Side::right;
    } else if (winner != Behaviour::finding_ball && winner != Behaviour::finding_goal) {
        source_ = -1;
        forced_ = Side::unknown;
    }
}

}  // namespace behaviors
