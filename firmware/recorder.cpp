// The flight recorder's firmware side: the file header from the config and the cycle table, one
// CycleRecord a cycle from the blackboard, a frame every frame_every cycles, the drain.
#include "firmware/recorder.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "firmware/version.hpp"
#include "hal/log/sha256.hpp"

namespace fw {

namespace {

using namespace hal::log;

void copy_name(char* dst, std::size_t n, const char* src) {
    std::snprintf(dst, n, "%s", src ? src : "");
}

LogObject to_log(const vision::ObjectObservation& o) {
    LogObject l{};
    l.seen = o.seen;
    l.range_ok = o.range_ok;
    l.area_px = o.area_px;
    l.cx = o.cx;
    l.cy = o.cy;
    l.x0 = o.x0;
    l.y0 = o.y0;
    l.x1 = o.x1;
    l.y1 = o.y1;
    l.bearing_deg = o.bearing_deg;
    l.distance_cm = o.distance_cm;
    return l;
}

LogSighting to_log(const behaviors::Sighting& s) {
    LogSighting l{};
    l.last_seen_us = s.last_seen_us;
    l.bearing_deg = s.bearing_deg;
    l.distance_cm = s.distance_cm;
    l.side = static_cast<std::uint8_t>(s.side);
    l.lateral = static_cast<std::uint8_t>(s.lateral);
    l.seen_now = s.seen_now;
    return l;
}

void put_percept(CycleRecord& c, const vision::Percept& p) {
    c.ball = to_log(p.ball);
    c.goal = to_log(p.goal);
    c.line = to_log(p.line);
    const vision::LineFeatures& f = p.line_features;
    c.line_features = LogLineFeatures{f.roundness, f.compactness, f.convexity, f.phi,    f.cont_length, f.mean_length,
                                      f.sr_row2,   f.sr_col2,     f.ic_row,    f.ic_col, f.ic_radius,   p.line_seen,
                                      {}};
    c.run_overflows = p.run_overflows;
    c.region_overflows = p.region_overflows;
}

void put_control(CycleRecord& c, const Blackboard& bb) {
    const behaviors::Memory& m = bb.controller.memory();
    c.memory.ball = to_log(m.ball);
    c.memory.goal = to_log(m.goal);
    c.memory.wall_last_seen_us = m.wall.last_seen_us;
    c.memory.wall_tilt_deg = m.wall.tilt_deg;
    c.memory.wall_bottom_row = m.wall.bottom_row;
    c.memory.wall_bearing_deg = m.wall.bearing_deg;
    c.memory.wall_seen_now = m.wall.seen_now;
    c.memory.wall_bearing_known = m.wall.bearing_known;
    c.memory.ball_held = m.ball_held;
    c.memory.held_since_us = m.held_since_us;
    c.memory.held_last_us = m.held_last_us;

    const behaviors::ArbiterReport& a = bb.controller.report();
    c.arbiter.t_us = a.t_us;
    c.arbiter.winner = static_cast<std::uint8_t>(a.winner);
    c.arbiter.active = a.active;
    c.arbiter.inhibited = a.inhibited;
    c.arbiter.suppressed = a.suppressed;
    c.arbiter.tree_class = a.tree_class;
    c.arbiter.via = a.via;
    c.arbiter.flags = static_cast<std::uint8_t>((a.shot_long ? kArbShotLong : 0) | (a.stall_escape ? kArbStallEscape : 0) |
                                                (a.guarded ? kArbGuarded : 0) | (a.filtered ? kArbFiltered : 0));
    c.arbiter.clearance_cm = a.clearance_cm;

    c.command.t_us = bb.command.t_us;
    c.command.trans_mm_s = bb.command.trans_mm_s;
    c.command.rot_deg_s = bb.command.rot_deg_s;
    c.command.sent_trans_mm_s = bb.sent.trans_mm_s;
    c.command.sent_rot_deg_s = bb.sent.rot_deg_s;
    c.command.active = static_cast<std::uint8_t>(bb.command.active);
}

void put_base(CycleRecord& c, const Blackboard& bb) {
    const hal::BaseState& b = bb.base_state;
    c.base.t_us = b.t_us;
    c.base.x_mm = b.x_mm;
    c.base.y_mm = b.y_mm;
    c.base.theta_rad = b.theta_rad;
    c.base.left_mm_s = b.left_mm_s;
    c.base.right_mm_s = b.right_mm_s;
    c.base.battery_v = b.battery_v;
    c.base.flags = static_cast<std::uint8_t>((b.left_stall ? kBaseLeftStall : 0) | (b.right_stall ? kBaseRightStall : 0) |
                                             (b.motors_enabled ? kBaseMotorsEnabled : 0) | (b.link_ok ? kBaseLinkOk : 0));
    c.base.front_bumpers = b.front_bumpers;
    c.base.rear_bumpers = b.rear_bumpers;
    c.base.status = static_cast<std::uint8_t>(bb.base_status);
}

// The whole configuration as the INI text --print-config writes (it loads back).
std::string config_as_text(const Config& cfg) {
    char* buf = nullptr;
    std::size_t n = 0;
    std::FILE* f = open_memstream(&buf, &n);
    if (!f) return std::string();
    print_config_reference(f, cfg);
    std::fclose(f);
    std::string s(buf, n);
    std::free(buf);
    return s;
}

}  // namespace

bool FlightRecorder::init(const Config& cfg, const ExecutiveCore& ex, const Stage<Blackboard>* table,
                          std::size_t count, hal::Clock& schedule, hal::Clock& meter, std::string& error) {
    close();
    meter_ = &meter;
    ex_ = &ex;
    frame_every_ = cfg.recorder.frame_every;
    last_safe_states_ = ex.loop_stats().safe_states;
    last_misses_ = ex.loop_stats().deadline_misses;
    config_text_ = config_as_text(cfg);

    FileHeader fh{};
    timespec wall{};
    clock_gettime(CLOCK_REALTIME, &wall);
    fh.wall_time_us = static_cast<std::int64_t>(wall.tv_sec) * 1000000 + wall.tv_nsec / 1000;
    fh.clock_us = schedule.now_us();
    fh.period_us = static_cast<std::uint32_t>(cfg.loop.period_us);
    fh.frame_every = static_cast<std::uint32_t>(cfg.recorder.frame_every);
    copy_name(fh.firmware_version, sizeof fh.firmware_version, firmware_version());
    copy_name(fh.model_path, sizeof fh.model_path, cfg.behaviors.avoid_model.c_str());
    sha256_file(cfg.behaviors.avoid_model.c_str(), fh.model_sha256);  // the firmware already read it
    fh.simulated = cfg.loop.realtime ? 0 : 1;
    fh.stage_count = static_cast<std::uint32_t>(std::min<std::size_t>(count, kMaxLogStages));
    for (std::uint32_t i = 0; i < fh.stage_count; ++i) {
        copy_name(fh.stages[i].name, sizeof fh.stages[i].name, table[i].name);
        fh.stages[i].budget_us = table[i].budget_us;
        fh.stages[i].every = table[i].rate_divider;
        fh.stages[i].required = table[i].required;
        fh.stages[i].after_fault = table[i].after_fault;
    }

    // Files are named by the run's start in UTC: DIR/soccer-YYYYMMDD-HHMMSS-NNN.log.
    std::tm tm{};
    gmtime_r(&wall.tv_sec, &tm);
    char prefix[64];
    std::strftime(prefix, sizeof prefix, "soccer-%Y%m%d-%H%M%S", &tm);
    char err[256];
    RecorderSettings s;
    s.ring_bytes = static_cast<std::size_t>(cfg.recorder.ring_bytes);
    s.file_bytes = static_cast<std::uint64_t>(cfg.recorder.file_bytes);
    s.drain_bytes = static_cast<std::size_t>(cfg.recorder.drain_bytes);
    s.flush_every = static_cast<int>(cfg.recorder.flush_every);
    s.flush_bytes = static_cast<std::size_t>(cfg.recorder.flush_bytes);
    if (!sink_.init(cfg.recorder.dir.c_str(), prefix, err, sizeof err) ||
        !rec_.init(s, fh, config_text_.data(), config_text_.size(), sink_, meter, err, sizeof err)) {
        error = err;
        return false;
    }
    return true;
}

void FlightRecorder::fill_cycle(const Blackboard& bb) {
    const CycleTrace& tr = ex_->trace();
    const LoopStats& ls = ex_->loop_stats();
    CycleRecord& c = cyc_;
    c = CycleRecord{};
    c.cycle = tr.cycle;
    c.deadline_us = tr.deadline_us;
    c.wake_us = tr.wake_us;
    c.capture_us = bb.frame.t_capture_us;
    c.frame_sequence = bb.frame.sequence;
    c.capture_status = static_cast<std::uint8_t>(bb.capture_status);
    c.stage_ran = static_cast<std::uint8_t>(tr.ran);
    c.stage_fault = static_cast<std::uint8_t>(tr.faulted);
    for (std::size_t i = 0; i < static_cast<std::size_t>(kMaxLogStages); ++i) {
        const bool ran = (tr.ran >> i) & 1u;
        c.stage_us[i] = ran || i == tr.running ? static_cast<std::uint32_t>(std::min<hal::Micros>(tr.stage_us[i], 0xFFFFFFFE))
                                               : kNotRun;
    }
    if (ls.safe_states != last_safe_states_) c.flags |= kCycSafeState;
    if (ls.deadline_misses != last_misses_) c.flags |= kCycDeadlineMiss;
    last_safe_states_ = ls.safe_states;
    last_misses_ = ls.deadline_misses;

    put_percept(c, bb.percept);
    put_control(c, bb);
    put_base(c, bb);

    c.safe_states = ls.safe_states;
    c.deadline_misses = ls.deadline_misses;
    for (int i = 1; i < 6; ++i) c.capture_faults += bb.faults.capture[i];
    c.bad_frames = bb.faults.bad_frames;
    c.base_link_down = bb.faults.base_link_down;
    c.base_faults = bb.faults.base_fault;
    const RecorderCounts& rc = rec_.counts();
    c.dropped_records = rc.dropped_records;
    c.dropped_bytes = rc.dropped_bytes;
    c.ring_high_water = static_cast<std::uint32_t>(rc.ring_high_water);
    c.ring_used = static_cast<std::uint32_t>(rec_.used());
}

void FlightRecorder::on_cycle(const Blackboard& bb, hal::Micros t0_us, hal::Micros budget_us) {
    if (!rec_.active()) return;
    const CycleTrace& tr = ex_->trace();
    rec_.set_cycle(tr.cycle);
    fill_cycle(bb);
    // A frame when due and captured this cycle; it goes in only with its cycle record.
    const vision::CaptureImage& im = bb.frame.image;
    const bool captured = (tr.ran & 1u) && !(tr.faulted & 1u);
    const bool due = frame_every_ > 0 && tr.cycle % static_cast<std::uint64_t>(frame_every_) == 0 && captured &&
                     im.width > 0 && im.height > 0;
    const std::size_t pixels = due ? static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 3 : 0;
    if (due && rec_.fits(sizeof(CycleRecord), sizeof(RecordHeader) + sizeof(FrameRecord) + pixels)) cyc_.flags |= kCycFrame;
    if (due && !(cyc_.flags & kCycFrame)) rec_.count_dropped(sizeof(FrameRecord) + pixels);
    rec_.append(RecordType::cycle, &cyc_, sizeof cyc_);
    if (cyc_.flags & kCycFrame) {
        FrameRecord fr{};
        fr.cycle = tr.cycle;
        fr.capture_us = bb.frame.t_capture_us;
        fr.sequence = bb.frame.sequence;
        fr.width = static_cast<std::uint16_t>(im.width);
        fr.height = static_cast<std::uint16_t>(im.height);
        fr.pixel_format = kPixelRgb8;
        const std::uint8_t* src = reinterpret_cast<const std::uint8_t*>(im.px);
        if (im.width != vision::CaptureImage::kStride) {  // rows with padding: pack them
            for (int y = 0; y < im.height; ++y)
                std::memcpy(rgb_ + static_cast<std::size_t>(y) * im.width * 3, im.row(y), static_cast<std::size_t>(im.width) * 3);
            src = rgb_;
        }
        rec_.append(RecordType::frame, &fr, sizeof fr, src, pixels);
    }
    const hal::Micros spent = meter_->now_us() - t0_us;
    rec_.drain(std::max<hal::Micros>(budget_us - spent, 0));
}

void FlightRecorder::record_truth(const TruthRecord& t) { rec_.append(RecordType::truth, &t, sizeof t); }

void FlightRecorder::close() {
    if (!rec_.active()) return;
    rec_.close(ex_ ? ex_->loop_stats().cycles : 0, 5000000);
}

}  // namespace fw
