// The geometric layer (beyond the thesis): what the robot knows of the field's walls in the
// odometry frame, and what it does with that. Before the behaviours run, observe() takes the
// odometry, the walls of this percept (the wall map), the goal mouth and the field's size
// (the walls not seen follow from those seen), and keeps the way round a ball at a wall. After
// the arbiter, apply() takes the winner's command and returns the one that goes out, with a
// report: the wall guard flips turns that would meet a known wall, then the safety filter picks
// the nearest command that can still stop short of one. Off (wall_guard = false, or no
// odometry): apply() hands the command through unchanged.
#pragma once
#include <cstdint>

#include "behaviors/geometry/config.hpp"
#include "behaviors/geometry/guard.hpp"
#include "behaviors/geometry/playback.hpp"
#include "behaviors/geometry/safety_filter.hpp"
#include "behaviors/geometry/wall_map.hpp"
#include "behaviors/geometry/way_round.hpp"
#include "behaviors/memory.hpp"
#include "behaviors/motion.hpp"
#include "vision/percept.hpp"

namespace behaviors {

struct GeometryReport {
    bool guarded = false;          // the wall guard replaced the winner's command
    bool filtered = false;         // the safety filter changed the command
    Side flipped = Side::unknown;  // the guard flipped a turn to this side this cycle
    MotionCommand wanted;          // the command before the safety filter
    float clearance_cm = 1e9f;     // outline's clearance to the known walls now (1e9: none known)
};

struct GeometryStats {
    std::uint64_t guard_vetoes = 0;
    std::uint64_t filter_changes = 0;
    std::uint64_t filter_no_safe = 0;
};

class GeometricLayer {
public:
    void init(const GeometryConfig& cfg);
    void reset();
    // Before the behaviours: odometry (nullptr: none this cycle), walls, mouth, field, way round.
    void observe(const vision::Percept& p, std::int64_t now_us, const Odometry* odo, const Memory& m,
                 bool avoid_running);
    // The layer runs: wall_guard on and odometry valid.
    bool on() const { return cfg_.wall_guard && track_.valid(); }

    // The way round a ball at a wall (approaching ball follows its waypoint while it is on).
    bool way_round_active() const { return way_round_.active(); }
    Waypoint waypoint(std::int64_t now_us) const { return way_round_.waypoint(playback(), cfg_, now_us); }
    WayRoundVet vet_way_round(const vision::Percept& p, std::int64_t now_us, float back_mm_s, MotionCommand& out) {
        return way_round_.vet(playback(), cfg_, p, now_us, back_mm_s, out);
    }
    int way_round_phase() const { return way_round_.active() ? way_round_.phase() : -1; }

    // After the arbiter: the winner's command in, the command that goes out (in place) and the
    // report. winner becomes avoiding when the guard takes over; search_forced: the running
    // search already turns a side the guard chose.
    GeometryReport apply(const vision::Percept& p, std::int64_t now_us, const Memory& m, bool search_forced,
                         Behaviour& winner, MotionCommand& out);

    const WallMap& wall_map() const { return map_; }
    GeometryStats stats() const { return {guard_.vetoes(), safety_.changes, safety_.no_safe}; }

private:
    Playback playback() const { return Playback(cfg_, footprint_, track_, map_); }
    // The goal mouth from this percept's goal (its bearing where it meets a seen wall), f the
    // pose the frame was taken at.
    void update_mouth(const vision::Percept& p, const Pose2f& f);

    GeometryConfig cfg_;
    Footprint footprint_;
    Track track_;
    WallMap map_;
    WallGuard guard_;
    WayRound way_round_;
    SafetyStats safety_;
};

}  // namespace behaviors
