// The live view's socket server (see live_view.hpp).
#include "firmware/live_view.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace fw {

namespace {
void put(LiveObject& o, const vision::ObjectObservation& v) {
    o.seen = v.seen;
    o.range_ok = v.range_ok;
    o.area_px = v.area_px;
    o.cx = v.cx;
    o.cy = v.cy;
    o.x0 = v.x0;
    o.y0 = v.y0;
    o.x1 = v.x1;
    o.y1 = v.y1;
    o.bearing_deg = v.bearing_deg;
    o.distance_cm = v.distance_cm;
}
}  // namespace

bool LiveServer::open(const char* path, std::string& error) {
    close();
    sockaddr_un addr{};
    if (std::strlen(path) >= sizeof addr.sun_path) {
        error = std::string("[viewer] socket=") + path + ": path longer than " + std::to_string(sizeof addr.sun_path - 1);
        return false;
    }
    addr.sun_family = AF_UNIX;
    std::strcpy(addr.sun_path, path);
    listen_fd_ = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) {
        error = std::string("[viewer] socket: ") + std::strerror(errno);
        return false;
    }
    unlink(path);  // a socket file left by an earlier run
    if (bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || listen(listen_fd_, kMaxClients) != 0) {
        error = std::string("[viewer] socket=") + path + ": " + std::strerror(errno);
        ::close(listen_fd_);
        listen_fd_ = -1;
        return false;
    }
    std::strcpy(path_, path);
    rec_.magic = kLiveMagic;
    rec_.version = kLiveVersion;
    return true;
}

void LiveServer::close() {
    for (int& c : client_)
        if (c >= 0) {
            ::close(c);
            c = -1;
        }
    if (listen_fd_ >= 0) {
        ::close(listen_fd_);
        listen_fd_ = -1;
        unlink(path_);
    }
}

int LiveServer::clients() const {
    int n = 0;
    for (int c : client_) n += c >= 0;
    return n;
}

void LiveServer::fill(const Blackboard& bb) {
    rec_.t_us = bb.clock ? bb.clock->now_us() : 0;
    rec_.capture_us = bb.frame.t_capture_us;
    put(rec_.ball, bb.percept.ball);
    put(rec_.goal, bb.percept.goal);
    put(rec_.line, bb.percept.line);
    rec_.line_seen = bb.percept.line_seen;
    rec_.line_ic_row = bb.percept.line_features.ic_row;
    rec_.work_width = static_cast<std::uint16_t>(bb.vision.class_map().width);
    rec_.active = static_cast<std::uint8_t>(bb.command.active);
    rec_.trans_mm_s = bb.command.trans_mm_s;
    rec_.rot_deg_s = bb.command.rot_deg_s;
    const vision::CaptureImage& im = bb.frame.image;
    rec_.width = static_cast<std::uint16_t>(im.width);
    rec_.height = static_cast<std::uint16_t>(im.height);
    if (im.width == 160 && im.height == 120)
        for (int y = 0; y < 120; ++y) std::memcpy(rec_.rgb + y * 160 * 3, im.row(y), 160 * 3);
    if (!ex_) return;
    rec_.cycle = ex_->loop_stats().cycles;
    const std::size_t n = ex_->stage_count() < kLiveStages ? ex_->stage_count() : kLiveStages;
    rec_.stage_count = static_cast<std::uint16_t>(n);
    for (std::size_t i = 0; i < n; ++i) {
        const DurationStats& d = ex_->stage_stats(i).time;
        std::strncpy(rec_.stage_name[i], ex_->stage(i).name, sizeof rec_.stage_name[i] - 1);
        rec_.budget_us[i] = ex_->stage(i).budget_us;
        // The mean of its runs since the previous record (the last run's time when served every
        // cycle); none since: not run.
        const std::uint64_t runs = d.n - last_n_[i];
        rec_.stage_us[i] = runs ? static_cast<std::uint32_t>((static_cast<std::uint64_t>(d.sum_us) - last_sum_[i]) / runs)
                                : 0xFFFFFFFFu;
        last_n_[i] = d.n;
        last_sum_[i] = static_cast<std::uint64_t>(d.sum_us);
    }
}

void LiveServer::serve(const Blackboard& bb) {
    if (listen_fd_ < 0) return;
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
        int* slot = nullptr;
        for (int& c : client_)
            if (c < 0) {
                slot = &c;
                break;
            }
        if (slot) {
            *slot = fd;
            ++accepted_;
        } else {
            ::close(fd);  // full: the newcomer is turned away
        }
    }
    if (clients() == 0) return;
    fill(bb);
    for (int& c : client_) {
        if (c < 0) continue;
        const ssize_t r = send(c, &rec_, sizeof rec_, MSG_DONTWAIT | MSG_NOSIGNAL);
        if (r == static_cast<ssize_t>(sizeof rec_)) {
            ++sent_;
        } else if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            ++missed_;
        } else {
            ::close(c);  // gone (EPIPE, ECONNRESET)
            c = -1;
        }
    }
}

void serve_live(LiveServer& s, const Blackboard& bb) { s.serve(bb); }

}  // namespace fw
