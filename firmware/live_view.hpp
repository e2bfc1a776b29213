// The live view: when [viewer] socket=PATH is set, the firmware serves its newest cycle (percept,
// behaviour, command, stage times and the frame) on a local UNIX socket for tools/viewer
// --connect PATH. Nothing listens by default. Served from the telemetry stage: non-blocking
// accept and send, at most kMaxClients; a client that does not keep up misses records (counted),
// the loop never waits. Static memory; nothing allocated after open().
//
// Wire format, version 1: SOCK_SEQPACKET, one LiveRecord per message, little-endian, no implicit
// padding. The objects have the recorder's LogObject layout (hal/log/format.hpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "firmware/cycle.hpp"
#include "firmware/executive.hpp"

namespace fw {

inline constexpr std::uint32_t kLiveMagic = 0x564C3250u;  // bytes "P2LV"
inline constexpr std::uint16_t kLiveVersion = 1;
inline constexpr int kLiveStages = 8;

struct LiveObject {
    std::uint8_t seen, range_ok, pad[2];
    std::int32_t area_px;
    float cx, cy;                   // centroid, work-image pixels
    std::int16_t x0, y0, x1, y1;    // bounding box, work-image pixels, inclusive
    float bearing_deg, distance_cm;
};
static_assert(sizeof(LiveObject) == 32, "LiveObject layout");

struct LiveRecord {
    std::uint32_t magic;            // kLiveMagic
    std::uint16_t version;          // kLiveVersion
    std::uint16_t stage_count;
    std::uint64_t cycle;            // executive cycles run
    std::int64_t t_us;              // the firmware's clock when served
    std::int64_t capture_us;        // the frame's capture time
    LiveObject ball, goal, line;
    float line_ic_row;              // the wall line's inner-circle row (the avoid tree's input)
    std::uint8_t line_seen;
    std::uint8_t active;            // behaviors::Behaviour
    std::uint16_t work_width;       // vision's work image (80)
    std::int32_t trans_mm_s, rot_deg_s;
    char stage_name[kLiveStages][12];
    std::uint32_t stage_us[kLiveStages];   // mean of the runs since the previous record; 0xFFFFFFFF: none
    std::uint32_t budget_us[kLiveStages];
    std::uint16_t width, height;    // the frame: 160 x 120, RGB bytes, rows top to bottom
    std::uint32_t pad;
    std::uint8_t rgb[160 * 120 * 3];
};
static_assert(sizeof(LiveRecord) % 8 == 0, "LiveRecord layout");

class LiveServer {
public:
    static constexpr int kMaxClients = 4;
    // Binds and listens (a stale socket file at path is replaced). false with the reason.
    bool open(const char* path, std::string& error);
    void close();
    bool is_open() const { return listen_fd_ >= 0; }
    ~LiveServer() { close(); }
    // The executive whose stage times go out (set once, before the first cycle).
    void attach(const Executive<Blackboard>& ex) { ex_ = &ex; }
    // One telemetry-stage call: takes a waiting client, fills the record from the blackboard,
    // sends it to every client that can take it now.
    void serve(const Blackboard& bb);

    std::uint64_t sent() const { return sent_; }
    std::uint64_t missed() const { return missed_; }     // a client's buffer was full
    std::uint64_t accepted() const { return accepted_; }
    int clients() const;

private:
    void fill(const Blackboard& bb);
    int listen_fd_ = -1;
    int client_[kMaxClients] = {-1, -1, -1, -1};
    char path_[108] = {};
    const Executive<Blackboard>* ex_ = nullptr;
    std::uint64_t last_sum_[kLiveStages] = {}, last_n_[kLiveStages] = {};
    std::uint64_t sent_ = 0, missed_ = 0, accepted_ = 0;
    LiveRecord rec_{};
};

// The telemetry stage's call (firmware/cycle.cpp).
void serve_live(LiveServer& s, const Blackboard& bb);

}  // namespace fw
