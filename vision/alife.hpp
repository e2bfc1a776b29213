// Artificial Life pixel classifier (thesis 3.2.2): agents living on the work image gather on
// pixels of the colour classes; the output is the class of the pixels under "+" agents.
#pragma once
#include <cstdint>

#include "vision/classifiers.hpp"

namespace vision {

class AlifeClassifier final : public PixelClassifier {
public:
    static constexpr int kMaxAgents = 2500;
    static constexpr int kMaxPixels = 160 * 120;  // largest world (image) supported

    AlifeClassifier() = default;
    const char* name() const override { return "alife"; }
    // Seed, agent count (clamped to kMaxAgents and the image's pixel count) and turns per frame.
    // Takes effect at the next classify (agents are re-placed).
    void set_params(std::uint64_t seed, int agents, int steps_per_frame);
    void configure(const Thresholds& t) override { sense_.configure(t); }
    // Images larger than kMaxPixels get an all-zero map and count in oversize_frames().
    void classify(View<const Rgb8> rgb, View<const Huv8> huv, View<std::uint8_t> out) override;
    // Forget the agents' positions: the next frame places them afresh from the seed.
    void reset() { placed_ = false; }

    int num_agents() const { return num_agents_; }
    int num_plus() const { return num_plus_; }
    std::uint32_t oversize_frames() const { return oversize_; }
    // Which movement rule the agents used in the last frame (thesis names), for tests/docs.
    enum Move : int { kRandom, kStay, kToCandidate, kGather, kGatherAvoid, kCrowd, kNoForce, kMoveKinds };
    std::uint32_t move_count(Move m) const { return moves_[m]; }

private:
    // The world is kept with a one-pixel frame of wall cells around the image, so neighbour
    // look-ups need no bounds checks. Positions are indices into that padded grid.
    static constexpr int kMaxGrid = (160 + 2) * (120 + 2);
    static constexpr std::int16_t kEmpty = -1;
    static constexpr std::int16_t kWall = -2;
    struct Agent {
        std::int32_t cell;
        bool plus;
    };
    std::uint32_t rand_below(std::uint32_t n);
    void place(int w, int h);
    void turn(int i, View<const Rgb8> rgb, View<const Huv8> huv);
    // Class mask of a grid cell, computed once per frame when an agent first looks at it.
    std::uint8_t sense(int cell, View<const Rgb8> rgb, View<const Huv8> huv) {
        if (stamp_[cell] != frame_) {
            stamp_[cell] = frame_;
            const int x = cell % gw_ - 1, y = cell / gw_ - 1;
            sensed_[cell] = sense_.classify_pixel(rgb.at(x, y), huv.at(x, y));
        }
        return sensed_[cell];
    }

    BruceClassifier sense_;  // how an agent senses the colour under and around it
    Agent agents_[kMaxAgents] = {};
    std::int16_t occ_[kMaxGrid] = {};  // agent index per cell, kEmpty, or kWall (the frame)
    std::uint8_t sensed_[kMaxGrid] = {};
    std::uint16_t stamp_[kMaxGrid] = {};
    std::uint16_t frame_ = 0;
    int nb_[8] = {};                    // neighbour offsets N NE E SE S SW W NW in the grid
    std::uint64_t seed_ = 1;
    std::uint64_t rng_ = 1;
    int want_agents_ = kMaxAgents;
    int steps_ = 1;
    int num_agents_ = 0;
    int num_plus_ = 0;
    int w_ = 0, h_ = 0, gw_ = 0;
    bool placed_ = false;
    std::uint32_t oversize_ = 0;
    std::uint32_t moves_[kMoveKinds] = {};
};

}  // namespace vision
