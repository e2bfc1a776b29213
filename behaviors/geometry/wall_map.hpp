// Walls the robot has seen, kept in the odometry frame so they stay known once they leave the
// camera's narrow view (beside and behind the robot), and the clearance of the robot's footprint
// to them: what the avoid layer checks a motion command against before it goes out.
// Fixed capacity, no allocation; straight walls only (the field is a rectangle, so each wall is
// a half-plane the robot must stay inside).
#pragma once
#include <cstdint>

#include "vision/percept.hpp"

namespace behaviors {

// A pose in the odometry frame: cm and radians, counter-clockwise.
struct Pose2f {
    float x_cm = 0, y_cm = 0, th_rad = 0;
};

// n . p = c on the wall; n (unit) points to the side the robot was on when it saw the wall, so
// n . p - c is a point's clearance (cm), negative beyond the wall.
struct WallLine {
    float nx = 0, ny = 0, c = 0;
    float length_cm = 0;          // longest stretch seen of it
    std::int64_t seen_us = -1;    // last time a fit matched it
    bool misfit = false;          // off square to the field the other walls make (infer_field)
};

// The robot's outline points the clearance is taken at (robot frame, cm): 0/1 the left/right
// bumper corner, 2/3 the left/right fork tip, 4/5 the left/right rear corner.
struct Footprint {
    static constexpr int kPoints = 6;
    float x_cm[kPoints] = {};
    float y_cm[kPoints] = {};
    bool through_mouth[kPoints] = {true, true, true, true, true, true};  // false: the mouth is wall to it
};

struct WallMapConfig {
    float max_range_cm = 160.0f;    // profile points farther than this are left out (too coarse)
    float split_tol_cm = 3.0f;      // a stretch deviating more than this from its chord is split
    int corner_trim = 0;            // points left out each side of a corner (besides the corner point)
    int min_points = 6;             // a stretch needs this many profile points...
    float min_length_cm = 15.0f;    // ...and this length to become a wall
    float max_rms_cm = 2.0f;        // ...and fit its line this well
    float merge_deg = 15.0f;        // a fit within this angle...
    float merge_cm = 12.0f;         // ...and this offset of a known wall replaces it (newer is better)
    std::int64_t forget_us = 60000000;  // a wall not seen again for this long is dropped
};

class WallMap {
public:
    static constexpr int kCapacity = 6;
    static constexpr int kMaxFits = 8;  // lines fitted from one profile at most

    void reset();
    // Fits straight stretches to the profile (robot frame at pose, the pose the frame was taken
    // at) and merges them into the map; drops walls (and the goal point) not seen for cfg.forget_us.
    void update(const vision::WallProfile& w, const Pose2f& pose, std::int64_t now_us, const WallMapConfig& cfg);
    // Smallest clearance (cm) of the footprint's points (those in mask: bit k = point k) to the
    // known walls at pose; 1e9 when the map is empty.
    float clearance(const Pose2f& pose, const Footprint& fp, unsigned mask = 0x3fu) const;

    // The walls not seen, from those seen, the goal mouth and the field's size (a rectangle
    // length_cm x width_cm, the mouth in the middle of an end wall): each unseen wall whose
    // place follows is set as a fixed wall, slack_cm farther out than it follows. A wall's place
    // follows when its opposite wall is seen and which way the rectangle lies is known (the two
    // seen opposite walls' distance, the mouth's wall, or the robot too far from a wall for it
    // to be a side wall); a side wall's also from the mouth on an end wall. A seen wall more than
    // 15 deg off square to the rectangle the others agree on is marked a misfit (a fit across a
    // corner, say): it still counts in clearance() but not for the field or the mouth. Returns
    // how many walls were added.
    int infer_field(float length_cm, float width_cm, float slack_cm, const Pose2f& robot);
    // The goal mouth: an opening in the wall it lies on. (x, y) a point of the mouth on that wall,
    // (nx, ny) the wall's normal; points within half_width_cm of it along any known wall matching
    // that one (within 15 deg and 15 cm) do not count against it. clear_mouth() forgets it.
    void set_mouth(float x_cm, float y_cm, float nx, float ny, float half_width_cm);
    void clear_mouth() { mouth_ok_ = false; }
    // Where the goal was last seen (odometry frame, cm): vision's range less how far beyond the
    // mouth it lies on average, along the bearing; no wall needed. It places the field when the
    // mouth is not known: a seen wall the field's length from it is the end wall facing the
    // goal, one half the width from it a side wall; then the end wall facing the goal (the one
    // behind a robot at its own end) lies the length from the goal, and the side walls half the
    // width each side of it. Until the mouth is known, the goal's wall (seen or inferred) is
    // open half_width_cm each side of the point once the point has placed the field.
    void set_goal_point(float x_cm, float y_cm, float half_width_cm, std::int64_t now_us);
    void clear_goal_point() { goal_ok_ = goal_placed_ = false; }
    // The first seen wall (misfits left out) the ray from (ox, oy) along unit (dx, dy) meets,
    // approaching it: its index and the distance; -1 if none.
    int ray_hit(float ox, float oy, float dx, float dy, float& t_cm) const;
    const WallLine& known_line(int i) const { return i < n_ ? lines_[i] : fixed_[i - n_]; }
    int size() const { return n_; }
    int known() const { return n_ + nfixed_; }  // seen and inferred
    // Two known walls (seen, misfits left out, or inferred) at more than 45 deg to each other: a
    // corner, so where the robot is in the field is known on both axes, not just across one wall.
    bool corner_known() const;
    const WallLine& line(int i) const { return lines_[i]; }
    std::uint64_t overflows() const { return overflows_; }  // walls dropped to make room (the oldest)
    int last_fits() const { return last_fits_; }            // lines fitted from the last profile

private:
    // The slot (infer_field's numbering) of the end wall the goal point is on, the long axis
    // set from it; -1 when the point is not known or does not fit the seen walls.
    int goal_slot(const int* slot, const float* sx, const float* sy, float length_cm, float width_cm,
                  const Pose2f& robot, int& long_axis) const;

    WallLine lines_[kCapacity];
    int n_ = 0;
    WallLine fixed_[4];  // the walls infer_field() added (at most the rectangle's four)
    int nfixed_ = 0;
    bool mouth_ok_ = false;
    // An opening in a wall: a point of it on the wall, the wall's normal, half its width.
    struct Opening {
        float x = 0, y = 0, nx = 0, ny = 0, half = 0;
    };
    Opening mouth_;
    bool goal_ok_ = false;
    bool goal_placed_ = false;  // infer_field placed the field from the goal point: its wall's normal
    Opening goal_;  // the goal point; its normal once infer_field placed the field from it
    std::int64_t goal_seen_us_ = -1;
    int last_fits_ = 0;
    std::uint64_t overflows_ = 0;
};

}  // namespace behaviors
