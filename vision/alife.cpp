// Agent rules of thesis 3.2.2 (Figures 3.6-3.10); the readings chosen where the text is
// ambiguous are listed in docs/vision.md ("Artificial Life classifier").
#include "vision/alife.hpp"

namespace vision {

void AlifeClassifier::set_params(std::uint64_t seed, int agents, int steps_per_frame) {
    seed_ = seed;
    want_agents_ = agents < 0 ? 0 : (agents > kMaxAgents ? kMaxAgents : agents);
    steps_ = steps_per_frame < 1 ? 1 : steps_per_frame;
    placed_ = false;
}

std::uint32_t AlifeClassifier::rand_below(std::uint32_t n) {
    // xorshift64*: small, fast, and the same sequence on every platform.
    rng_ ^= rng_ >> 12;
    rng_ ^= rng_ << 25;
    rng_ ^= rng_ >> 27;
    const std::uint64_t r = rng_ * 0x2545F4914F6CDD1DULL;
    return static_cast<std::uint32_t>(((r >> 32) * n) >> 32);
}

void AlifeClassifier::place(int w, int h) {
    w_ = w;
    h_ = h;
    gw_ = w + 2;
    const int gh = h + 2;
    const int d[8][2] = {{0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}};
    for (int k = 0; k < 8; ++k) nb_[k] = d[k][1] * gw_ + d[k][0];
    rng_ = seed_ * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL;
    if (rng_ == 0) rng_ = 1;
    for (int c = 0; c < gw_ * gh; ++c) {
        const int x = c % gw_, y = c / gw_;
        const bool wall = x == 0 || y == 0 || x == gw_ - 1 || y == gh - 1;
        occ_[c] = wall ? kWall : kEmpty;
        stamp_[c] = 0;
        sensed_[c] = 0;
    }
    frame_ = 0;
    const int npx = w * h;
    num_agents_ = want_agents_ < npx ? want_agents_ : npx;
    for (int i = 0; i < num_agents_; ++i) {
        int c;
        do {
            const int p = static_cast<int>(rand_below(static_cast<std::uint32_t>(npx)));
            c = (p / w + 1) * gw_ + p % w + 1;
        } while (occ_[c] != kEmpty);
        occ_[c] = static_cast<std::int16_t>(i);
        agents_[i] = Agent{c, false};
    }
    placed_ = true;
}

void AlifeClassifier::turn(int i, View<const Rgb8> rgb, View<const Huv8> huv) {
    Agent& a = agents_[i];
    a.plus = sense(a.cell, rgb, huv) != 0;

    int occupant[8];
    bool any_agent = false;
    for (int d = 0; d < 8; ++d) {
        occupant[d] = occ_[a.cell + nb_[d]];
        any_agent |= occupant[d] >= 0;
    }
    auto is_free = [&](int d) { return occupant[d] == kEmpty; };
    auto pick = [&](const bool* ok) -> int {  // uniformly among the allowed directions
        int dirs[8], n = 0;
        for (int d = 0; d < 8; ++d)
            if (ok[d]) dirs[n++] = d;
        return n == 0 ? -1 : dirs[rand_below(static_cast<std::uint32_t>(n))];
    };

    int dir = -1;
    if (!any_agent) {
        // Nobody around: every inside neighbour is free; look at their colours.
        bool cand[8], free_px[8];
        bool any_cand = false;
        for (int d = 0; d < 8; ++d) {
            free_px[d] = is_free(d);
            cand[d] = free_px[d] && sense(a.cell + nb_[d], rgb, huv) != 0;
            any_cand |= cand[d];
        }
        if (!any_cand) {
            if (a.plus) {
                moves_[kStay]++;
            } else {
                moves_[kRandom]++;
                dir = pick(free_px);
            }
        } else {
            // Candidates around: move to one (thesis: when on a candidate; chosen here for "-"
            // agents as well, the text gives no rule for them).
            moves_[kToCandidate]++;
            dir = pick(cand);
        }
    } else {
        // Forces of Figure 3.6: north = the row above (NW, N, NE), south = the row below,
        // east = the right column, west = the left column; "+" agents add 1, "-" subtract 1.
        int f[8] = {};
        for (int d = 0; d < 8; ++d)
            if (occupant[d] >= 0) f[d] = agents_[occupant[d]].plus ? 1 : -1;
        const int north = f[7] + f[0] + f[1];
        const int south = f[5] + f[4] + f[3];
        const int east = f[1] + f[2] + f[3];
        const int west = f[7] + f[6] + f[5];
        const int dy = north > south ? -1 : (south > north ? 1 : 0);
        const int dx = east > west ? 1 : (west > east ? -1 : 0);
        // Direction index of (dx, dy) in the order N NE E SE S SW W NW.
        static constexpr int kDir[3][3] = {{7, 0, 1}, {6, -1, 2}, {5, 4, 3}};  // [dy + 1][dx + 1]
        const int target = kDir[dy + 1][dx + 1];
        if (target < 0) {
            moves_[kNoForce]++;
        } else if (is_free(target)) {
            moves_[kGather]++;
            dir = target;
        } else {
            // Gather and avoid: the two neighbours flanking the wanted direction.
            bool ok[8] = {};
            ok[(target + 1) & 7] = is_free((target + 1) & 7);
            ok[(target + 7) & 7] = is_free((target + 7) & 7);
            dir = pick(ok);
            if (dir >= 0) {
                moves_[kGatherAvoid]++;
            } else {
                // Crowd around group: any empty neighbour.
                bool free_px[8];
                for (int d = 0; d < 8; ++d) free_px[d] = is_free(d);
                moves_[kCrowd]++;
                dir = pick(free_px);
            }
        }
    }
    if (dir < 0) return;
    occ_[a.cell] = kEmpty;
    a.cell += nb_[dir];
    occ_[a.cell] = static_cast<std::int16_t>(i);
    a.plus = sense(a.cell, rgb, huv) != 0;
}

void AlifeClassifier::classify(View<const Rgb8> rgb, View<const Huv8> huv, View<std::uint8_t> out) {
    for (int y = 0; y < out.height; ++y) {
        std::uint8_t* o = out.row(y);
        for (int x = 0; x < out.width; ++x) o[x] = 0;
    }
    num_plus_ = 0;
    for (std::uint32_t& m : moves_) m = 0;
    if ((out.width + 2) * (out.height + 2) > kMaxGrid || out.width > 160 || out.height <= 0 || out.width <= 0) {
        ++oversize_;
        return;
    }
    if (!placed_ || out.width != w_ || out.height != h_) place(out.width, out.height);
    // Stamps: the frame cells are never sensed (their stamp stays 0, frame_ never is 0 here).
    if (++frame_ == 0) {  // wrapped after 65535 frames: forget all stamps once
        for (int c = 0; c < gw_ * (h_ + 2); ++c) stamp_[c] = 0;
        frame_ = 1;
    }
    // The agent manager: turns in index order; moves update the occupancy at once, so two
    // agents never share a pixel.
    for (int s = 0; s < steps_; ++s)
        for (int i = 0; i < num_agents_; ++i) turn(i, rgb, huv);
    for (int i = 0; i < num_agents_; ++i) {
        const Agent& a = agents_[i];
        if (!a.plus) continue;
        ++num_plus_;
        out.at(a.cell % gw_ - 1, a.cell / gw_ - 1) = sense(a.cell, rgb, huv);
    }
}

}  // namespace vision
