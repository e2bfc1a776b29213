// CONFIG (0x20) packet layout, both directions (see config_packet.hpp).
#include "hal/p2os/config_packet.hpp"

#include <cstring>

namespace hal::p2os {

namespace {
// One walker for both directions, so the encoder and the parser cannot disagree on the order.
struct Walk {
    std::uint8_t* out = nullptr;        // encoding
    const std::uint8_t* in = nullptr;   // parsing
    std::size_t cap = 0, pos = 0;
    int fields = 0;
    bool ok = true;

    void str(char* s, std::size_t size) {
        if (!ok) return;
        if (out) {
            const std::size_t l = std::strlen(s) + 1;
            if (pos + l > cap) { ok = false; return; }
            std::memcpy(out + pos, s, l);
            pos += l;
        } else {
            std::size_t l = 0;
            while (pos + l < cap && in[pos + l] != 0) ++l;
            if (pos + l >= cap) { ok = false; return; }  // no NUL: the packet ended
            const std::size_t k = l < size - 1 ? l : size - 1;
            std::memcpy(s, in + pos, k);
            s[k] = 0;
            pos += l + 1;
        }
        ++fields;
    }
    template <typename T>
    void num(T& v) {
        if (!ok) return;
        if (pos + sizeof(T) > cap) { ok = false; return; }
        if (out) {
            const auto u = static_cast<std::uint16_t>(v);
            out[pos] = static_cast<std::uint8_t>(u & 0xFF);
            if (sizeof(T) == 2) out[pos + 1] = static_cast<std::uint8_t>(u >> 8);
        } else {
            std::uint16_t u = in[pos];
            if (sizeof(T) == 2) u = static_cast<std::uint16_t>(u | (in[pos + 1] << 8));
            v = static_cast<T>(u);
        }
        pos += sizeof(T);
        ++fields;
    }
};

void walk(Walk& w, RobotConfigPacket& c) {
    w.str(c.robot_type, sizeof c.robot_type);
    w.str(c.subtype, sizeof c.subtype);
    w.str(c.serial, sizeof c.serial);
    w.num(c.four_mots);
    w.num(c.rot_vel_top); w.num(c.trans_vel_top); w.num(c.rot_acc_top); w.num(c.trans_acc_top);
    w.num(c.pwm_max);
    w.str(c.name, sizeof c.name);
    w.num(c.sip_cycle_ms); w.num(c.host_baud); w.num(c.aux_baud);
    w.num(c.has_gripper); w.num(c.front_sonar); w.num(c.rear_sonar);
    w.num(c.low_battery_dv); w.num(c.rev_count); w.num(c.watchdog_ms); w.num(c.normal_mpacs);
    w.num(c.stall_val); w.num(c.stall_count); w.num(c.joy_vel); w.num(c.joy_rvel);
    w.num(c.rot_vel_max); w.num(c.trans_vel_max);
    w.num(c.rot_acc); w.num(c.rot_decel); w.num(c.rot_kp); w.num(c.rot_kv); w.num(c.rot_ki);
    w.num(c.trans_acc); w.num(c.trans_decel); w.num(c.trans_kp); w.num(c.trans_kv); w.num(c.trans_ki);
    w.num(c.front_bumps); w.num(c.rear_bumps); w.num(c.charger); w.num(c.sonar_cycle_ms);
    w.num(c.reset_baud); w.num(c.has_gyro); w.num(c.drift_factor);
    w.num(c.aux2_baud); w.num(c.aux3_baud); w.num(c.ticks_mm); w.num(c.shutdown_volts_dv);
    w.str(c.firmware_version, sizeof c.firmware_version);
}
constexpr int kUsableFields = 33;  // through TransDecel: the limits a client is held to
}  // namespace

std::size_t encode_config_body(const RobotConfigPacket& c, std::uint8_t* out, std::size_t cap) {
    if (cap < 1) return 0;
    out[0] = 0x20;
    Walk w;
    w.out = out + 1;
    w.cap = cap - 1;
    RobotConfigPacket copy = c;
    walk(w, copy);
    return w.ok ? w.pos + 1 : 0;
}

bool parse_config_body(const std::uint8_t* body, std::size_t n, RobotConfigPacket& out) {
    if (n < 1 || body[0] != 0x20) return false;
    out = RobotConfigPacket{};
    Walk w;
    w.in = body + 1;
    w.cap = n - 1;
    walk(w, out);
    out.fields = w.fields;
    return w.fields >= kUsableFields;
}

int hostbaud_code(int baud) {
    switch (baud) {
        case 9600: return 0;
        case 19200: return 1;
        case 38400: return 2;
        case 57600: return 3;
        case 115200: return 4;
        default: return -1;
    }
}

int hostbaud_speed(int code) {
    static const int kSpeeds[] = {9600, 19200, 38400, 57600, 115200};
    return code >= 0 && code < 5 ? kSpeeds[code] : 0;
}

}  // namespace hal::p2os
