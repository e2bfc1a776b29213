// The emulator's diagnostics: command names, unsupported / malformed packets with their bytes
// (rate-limited), and the decoded packet log of both directions (--log-packets).
#include <cstdio>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/emulator.hpp"

namespace hal::p2os {

const char* emu_command_name(std::uint8_t cmd) {
    switch (cmd) {
        case kPulse: return "PULSE/SYNC0";
        case kOpen: return "OPEN/SYNC1";
        case kClose: return "CLOSE/SYNC2";
        case kPolling: return "POLLING";
        case kEnable: return "ENABLE";
        case kSetA: return "SETA";
        case kSetV: return "SETV";
        case kSetO: return "SETO";
        case kMove: return "MOVE";
        case kRotate: return "ROTATE";
        case kSetRV: return "SETRV";
        case kVel: return "VEL";
        case kHead: return "HEAD";
        case kDHead: return "DHEAD";
        case kSay: return "SAY";
        case kConfig: return "CONFIG";
        case kEncoder: return "ENCODER";
        case kRVel: return "RVEL";
        case kDcHead: return "DCHEAD";
        case kSetRA: return "SETRA";
        case kSonar: return "SONAR";
        case kStop: return "STOP";
        case kDigOut: return "DIGOUT";
        case kVel2: return "VEL2";
        case kGripper: return "GRIPPER";
        case kIoRequest: return "IOREQUEST";
        case kBumpStall: return "BUMPSTALL";
        case kHostBaud: return "HOSTBAUD";
        case kEStop: return "E_STOP";
        case kBatteryInfo: return "BATTERYINFO";
        default: return "?";
    }
}

namespace {
const char* packet_name(std::uint8_t type) {
    switch (type) {
        case kSipStopped: return "SIP(stopped)";
        case kSipMoving: return "SIP(moving)";
        case kConfigPacket: return "CONFIG";
        case kEncoderPacket: return "ENCODER";
        case kIoPacket: return "IO";
        case 0: return "SYNC0";
        case 1: return "SYNC1";
        case 2: return "SYNC2";
        default: return "?";
    }
}

void hex(std::FILE* f, const std::uint8_t* b, std::size_t n) {
    for (std::size_t i = 0; i < n && i < 48; ++i) std::fprintf(f, " %02X", b[i]);
    if (n > 48) std::fprintf(f, " ...");
}
}  // namespace

bool PioneerEmulator::log_allowed(Micros now_us) {
    if (!log_) return false;
    if (now_us - log_window_us_ >= 1'000'000) {
        if (counters_.log_suppressed && log_lines_ > kLogPerSecond)
            std::fprintf(log_, "pioneer_emu: (%d lines suppressed in the last second)\n", log_lines_ - kLogPerSecond);
        log_window_us_ = now_us;
        log_lines_ = 0;
    }
    if (++log_lines_ > kLogPerSecond) {
        ++counters_.log_suppressed;
        return false;
    }
    return true;
}

void PioneerEmulator::log_bad(const char* what, const PacketView& p, Micros now_us) {
    if (!log_allowed(now_us)) return;
    std::fprintf(log_, "pioneer_emu: %.3f s: %s command %u (%s), body:", (now_us - log_t0_us_) * 1e-6, what,
                 p.data[0], emu_command_name(p.data[0]));
    hex(log_, p.data, p.n);
    std::fprintf(log_, "\n");
}

void PioneerEmulator::log_packet(const char* dir, const std::uint8_t* body, std::size_t n, Micros now_us) {
    if (!log_ || n == 0) return;
    const bool in = dir[0] == '<';
    std::fprintf(log_, "pioneer_emu: %.3f s %s %s", (now_us - log_t0_us_) * 1e-6, dir,
                 in ? emu_command_name(body[0]) : packet_name(body[0]));
    std::int32_t v = 0;
    if (in && decode_int_arg(body + 1, n - 1, v) == ArgStatus::ok) std::fprintf(log_, " %d", v);
    else if (in && n >= 3 && body[1] == kArgStr) std::fprintf(log_, " str[%u]", body[2]);
    std::fprintf(log_, " |");
    hex(log_, body, n);
    std::fprintf(log_, "\n");
}

}  // namespace hal::p2os
