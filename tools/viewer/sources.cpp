// The viewer's cycle sources (see sources.hpp).
#include "tools/viewer/sources.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/sim/cells.hpp"

namespace tools {

namespace {
void copy_map(const vision::Pipeline& p, ViewState& s) {
    const vision::View<const std::uint8_t> m = p.class_map();
    s.have_map = m.width > 0 && s.class_map.set_size(m.width, m.height);
    for (int y = 0; y < m.height && s.have_map; ++y)
        for (int x = 0; x < m.width; ++x) s.class_map.at(x, y) = m.at(x, y);
}

void get(vision::ObjectObservation& o, const fw::LiveObject& l) {
    o.seen = l.seen;
    o.range_ok = l.range_ok;
    o.area_px = l.area_px;
    o.cx = l.cx;
    o.cy = l.cy;
    o.x0 = l.x0;
    o.y0 = l.y0;
    o.x1 = l.x1;
    o.y1 = l.y1;
    o.bearing_deg = l.bearing_deg;
    o.distance_cm = l.distance_cm;
}
}  // namespace

bool InProcessSource::init(const fw::Config& cfg, int trial, std::string& error) {
    period_us_ = cfg.loop.period_us;
    if (!hal_->init(cfg, clock_.now_us(), error) ||
        !fw_->init(cfg, clock_, meter_, hal_->camera(), hal_->base(), error))
        return false;
    if (trial > 0) {
        hal::sim::World* w = hal_->world();
        if (!w || !hal_->sim_camera()) {
            error = "--only needs the simulated field ([camera] source=sim, [robot] port=sim)";
            return false;
        }
        hal::sim::InitialPoses poses;
        char buf[160];
        if (trial > hal::sim::kThesisTrialCount ||
            !hal::sim::initial_poses(hal::sim::kThesisTrials[trial - 1], cfg.sim.world, poses, buf, sizeof buf) ||
            !w->place_robot(poses.robot) || !w->place_ball(poses.ball_x_cm, poses.ball_y_cm)) {
            error = "--only " + std::to_string(trial) + ": no such thesis trial, or it does not fit the field";
            return false;
        }
    }
    if (hal_->replay())
        name_ = "replay: " + hal_->replay()->reader().describe();
    else if (hal_->world())
        name_ = trial > 0 ? "simulated field, thesis trial " + std::to_string(trial) : "simulated field";
    else
        name_ = "firmware";
    return true;
}

bool InProcessSource::step(ViewState& s) {
    if (hal_->replay() && hal_->replay()->finished()) {
        s.status = "end of recording";
        return false;
    }
    fw_->run_cycle();
    const fw::Blackboard& bb = fw_->blackboard();
    const fw::Executive<fw::Blackboard>& ex = fw_->executive();
    s.source = name_;
    s.cycle = ex.loop_stats().cycles;
    s.t_us = clock_.now_us();
    s.have_frame = bb.frame.image.width == 160;
    if (s.have_frame) s.frame = bb.frame.image;
    copy_map(bb.vision, s);
    s.percept = bb.percept;
    s.active = bb.command.active;
    s.trans_mm_s = bb.command.trans_mm_s;
    s.rot_deg_s = bb.command.rot_deg_s;
    s.stages = static_cast<int>(std::min<std::size_t>(ex.stage_count(), ViewState::kMaxStages));
    for (int i = 0; i < s.stages; ++i) {
        const fw::DurationStats& d = ex.stage_stats(static_cast<std::size_t>(i)).time;
        std::snprintf(s.stage_name[i], sizeof s.stage_name[i], "%s", ex.stage(static_cast<std::size_t>(i)).name);
        s.budget_us[i] = ex.stage(static_cast<std::size_t>(i)).budget_us;
        s.stage_us[i] = d.n == last_n_[i] + 1 ? static_cast<std::uint32_t>(static_cast<std::uint64_t>(d.sum_us) - last_sum_[i])
                                              : UINT32_MAX;
        last_n_[i] = d.n;
        last_sum_[i] = static_cast<std::uint64_t>(d.sum_us);
    }
    if (hal_->replay() && hal_->replay()->finished()) s.status = "end of recording";
    return true;
}

bool LiveSource::init(const fw::Config& cfg, const std::string& path, std::string& error) {
    period_us_ = cfg.loop.period_us;
    fw::Config c = cfg;
    c.apply_camera_model();
    const char* verr = nullptr;
    if (!vision_->init(c.vision, &verr)) {
        error = std::string("vision: ") + (verr ? verr : "cannot initialise");
        return false;
    }
    sockaddr_un addr{};
    if (path.size() >= sizeof addr.sun_path) {
        error = path + ": path too long for a UNIX socket";
        return false;
    }
    addr.sun_family = AF_UNIX;
    std::strcpy(addr.sun_path, path.c_str());
    fd_ = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
    if (fd_ < 0 || connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
        error = path + ": " + std::strerror(errno) + " (is the firmware running with [viewer] socket=" + path + "?)";
        return false;
    }
    path_ = path;
    return true;
}

LiveSource::~LiveSource() {
    if (fd_ >= 0) close(fd_);
}

bool LiveSource::step(ViewState& s) {
    // Wait up to a second for a record, then take the newest of those waiting.
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 1000) <= 0) {
        s.status = "waiting for the firmware";
        return true;
    }
    bool got = false;
    for (;;) {
        const ssize_t n = recv(fd_, rec_.get(), sizeof *rec_, got ? MSG_DONTWAIT : 0);
        if (n == 0) {
            s.status = "firmware closed the socket";
            return false;
        }
        if (n < 0) {
            if (got && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
            s.status = std::string("socket: ") + std::strerror(errno);
            return false;
        }
        if (n != static_cast<ssize_t>(sizeof *rec_) || rec_->magic != fw::kLiveMagic || rec_->version != fw::kLiveVersion) {
            s.status = "not a live record of this version";
            return false;
        }
        got = true;
    }
    const fw::LiveRecord& r = *rec_;
    s.source = "live " + path_;
    s.status.clear();
    s.cycle = r.cycle;
    s.t_us = r.t_us;
    s.have_frame = r.width == 160 && r.height == 120;
    if (s.have_frame) {
        s.frame.set_size(160, 120);
        for (int y = 0; y < 120; ++y) std::memcpy(s.frame.row(y), r.rgb + y * 160 * 3, 160 * 3);
        vision_->classify(vision::view(s.frame));
        copy_map(*vision_, s);
    }
    s.percept = vision::Percept{};
    get(s.percept.ball, r.ball);
    get(s.percept.goal, r.goal);
    get(s.percept.line, r.line);
    s.percept.line_seen = r.line_seen;
    s.percept.line_features.ic_row = r.line_ic_row;
    s.active = static_cast<behaviors::Behaviour>(r.active);
    s.trans_mm_s = r.trans_mm_s;
    s.rot_deg_s = r.rot_deg_s;
    s.stages = std::min<int>(r.stage_count, ViewState::kMaxStages);
    for (int i = 0; i < s.stages; ++i) {
        std::memcpy(s.stage_name[i], r.stage_name[i], sizeof s.stage_name[i]);
        s.stage_name[i][sizeof s.stage_name[i] - 1] = '\0';
        s.stage_us[i] = r.stage_us[i];
        s.budget_us[i] = r.budget_us[i];
    }
    return true;
}

}  // namespace tools
