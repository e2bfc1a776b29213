// Agent rules of thesis 3.2.2 (Figures 3.6-3.10); the readings chosen where the text is
// ambiguous are listed in docs/vision.md ("Artificial Life classifier").
#include "vision/alife.hpp"

namespace vision {

namespace {

// Neighbour order: N, NE, E, SE, S, SW, W, NW.
constexpr int kDx[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kDy[8] = {-1, -1, 0, 1, 1, 1, 0, -1};

}  // namespace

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
    rng_ = seed_ * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL;
    if (rng_ == 0) rng_ = 1;
    const int npx = w * h;
    for (int i = 0; i < npx; ++i) occ_[i] = -1;
    num_agents_ = want_agents_ < npx ? want_agents_ : npx;
    for (int i = 0; i < num_agents_; ++i) {
        int p;
        do {
            p = static_cast<int>(rand_below(static_cast<std::uint32_t>(npx)));
        } while (occ_[p] >= 0);
        occ_[p] = static_cast<std::int16_t>(i);
        agents_[i] = Agent{static_cast<std::int16_t>(p % w), static_cast<std::int16_t>(p / w), false};
    }
    placed_ = true;
}

void AlifeClassifier::turn(int i, View<const Rgb8> rgb, View<const Huv8> huv) {
    Agent& a = agents_[i];
    auto cand = [&](int x, int y) { return sense(x, y, rgb, huv) != 0; };
    a.plus = cand(a.x, a.y);

    // Look at the eight neighbours once: inside, occupant, candidate.
    bool inside[8], free_px[8], is_cand[8];
    int occupant[8];
    bool any_agent = false, any_cand = false;
    for (int d = 0; d < 8; ++d) {
        const int nx = a.x + kDx[d], ny = a.y + kDy[d];
        inside[d] = nx >= 0 && ny >= 0 && nx < w_ && ny < h_;
        occupant[d] = inside[d] ? occ_[ny * w_ + nx] : -1;
        free_px[d] = inside[d] && occupant[d] < 0;
        is_cand[d] = inside[d] && cand(nx, ny);
        any_agent |= occupant[d] >= 0;
        any_cand |= is_cand[d];
    }

    auto pick = [&](const bool* ok) -> int {  // uniformly among the allowed directions
        int dirs[8], n = 0;
        for (int d = 0; d < 8; ++d)
            if (ok[d]) dirs[n++] = d;
        return n == 0 ? -1 : dirs[rand_below(static_cast<std::uint32_t>(n))];
    };

    int dir = -1;
    if (!any_agent) {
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
            bool ok[8];
            for (int d = 0; d < 8; ++d) ok[d] = free_px[d] && is_cand[d];
            moves_[kToCandidate]++;
            dir = pick(ok);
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
        if (dx == 0 && dy == 0) {
            moves_[kNoForce]++;
        } else {
            int target = 0;
            for (int d = 0; d < 8; ++d)
                if (kDx[d] == dx && kDy[d] == dy) target = d;
            if (free_px[target]) {
                moves_[kGather]++;
                dir = target;
            } else {
                // Gather and avoid: the two neighbours flanking the wanted direction.
                bool ok[8] = {};
                ok[(target + 1) & 7] = free_px[(target + 1) & 7];
                ok[(target + 7) & 7] = free_px[(target + 7) & 7];
                dir = pick(ok);
                if (dir >= 0) {
                    moves_[kGatherAvoid]++;
                } else {
                    // Crowd around group: any empty neighbour.
                    moves_[kCrowd]++;
                    dir = pick(free_px);
                }
            }
        }
    }
    if (dir < 0) return;
    occ_[a.y * w_ + a.x] = -1;
    a.x = static_cast<std::int16_t>(a.x + kDx[dir]);
    a.y = static_cast<std::int16_t>(a.y + kDy[dir]);
    occ_[a.y * w_ + a.x] = static_cast<std::int16_t>(i);
    a.plus = is_cand[dir];
}

void AlifeClassifier::classify(View<const Rgb8> rgb, View<const Huv8> huv, View<std::uint8_t> out) {
    for (int y = 0; y < out.height; ++y) {
        std::uint8_t* o = out.row(y);
        for (int x = 0; x < out.width; ++x) o[x] = 0;
    }
    num_plus_ = 0;
    for (std::uint32_t& m : moves_) m = 0;
    if (out.width * out.height > kMaxPixels || out.width <= 0 || out.height <= 0) {
        ++oversize_;
        return;
    }
    if (!placed_ || out.width != w_ || out.height != h_) place(out.width, out.height);
    if (++frame_ == 0) {  // stamps wrapped: forget them all once every 65535 frames
        for (int p = 0; p < w_ * h_; ++p) stamp_[p] = 0;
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
        out.at(a.x, a.y) = sense(a.x, a.y, rgb, huv);
    }
}

}  // namespace vision
