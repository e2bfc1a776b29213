// SIP parsing, SIP encoding for the emulator, odometry unwrapping, identity reply.
#include "hal/p2os/sip.hpp"

#include <cmath>

#include "hal/p2os/codec.hpp"

namespace hal::p2os {

const char* sip_status_name(SipStatus s) {
    switch (s) {
        case SipStatus::ok: return "ok";
        case SipStatus::not_sip: return "not_sip";
        case SipStatus::too_short: return "too_short";
        case SipStatus::too_many_sonars: return "too_many_sonars";
    }
    return "?";
}

SipStatus parse_sip(const std::uint8_t* b, std::size_t n, Sip& s) {
    if (n < 1 || (b[0] != kSipStopped && b[0] != kSipMoving)) return SipStatus::not_sip;
    if (n < 12) return SipStatus::too_short;
    s = Sip{};
    s.type = b[0];
    s.xpos = get_u16(b + 1) & 0x7FFF;
    s.ypos = get_u16(b + 3) & 0x7FFF;
    s.theta = get_i16(b + 5);
    s.left_vel = get_i16(b + 7);
    s.right_vel = get_i16(b + 9);
    s.battery_dv = b[11];
    std::size_t i = 12;
    if (n >= i + 2) { s.has_stall = true; s.stall_bumpers = get_u16(b + i); i += 2; }
    if (n >= i + 2) { s.has_control = true; s.control = get_i16(b + i); i += 2; }
    if (n >= i + 2) { s.has_flags = true; s.flags = get_u16(b + i); i += 2; }
    if (n >= i + 1) { s.has_compass = true; s.compass = b[i]; i += 1; }
    if (n >= i + 1) {
        const std::size_t count = b[i];
        i += 1;
        if (count > kMaxSonars) return SipStatus::too_many_sonars;
        std::size_t k = 0;
        for (; k < count && n >= i + 3; ++k, i += 3) {
            s.sonar_number[k] = b[i];
            s.sonar_range[k] = get_u16(b + i + 1);
        }
        s.sonar_count = static_cast<std::uint8_t>(k);
        if (k < count) return SipStatus::ok;  // ended early inside the sonar list
    }
    if (n >= i + 5) {
        s.has_timer = true;
        s.timer = get_u16(b + i);
        s.analog = b[i + 2];
        s.digin = b[i + 3];
        s.digout = b[i + 4];
    }
    return SipStatus::ok;
}

std::size_t encode_sip_body(const Sip& s, std::uint8_t* b, std::size_t cap) {
    const std::size_t n = 1 + 11 + 2 + 2 + 2 + 1 + 1 + 3u * s.sonar_count + 5;
    if (n > cap || s.sonar_count > kMaxSonars) return 0;
    b[0] = s.type;
    put_u16(b + 1, s.xpos & 0x7FFF);
    put_u16(b + 3, s.ypos & 0x7FFF);
    put_u16(b + 5, static_cast<std::uint16_t>(s.theta));
    put_u16(b + 7, static_cast<std::uint16_t>(s.left_vel));
    put_u16(b + 9, static_cast<std::uint16_t>(s.right_vel));
    b[11] = s.battery_dv;
    put_u16(b + 12, s.stall_bumpers);
    put_u16(b + 14, static_cast<std::uint16_t>(s.control));
    put_u16(b + 16, s.flags);
    b[18] = s.compass;
    b[19] = s.sonar_count;
    std::size_t i = 20;
    for (std::size_t k = 0; k < s.sonar_count; ++k, i += 3) {
        b[i] = s.sonar_number[k];
        put_u16(b + i + 1, s.sonar_range[k]);
    }
    put_u16(b + i, s.timer);
    b[i + 2] = s.analog;
    b[i + 3] = s.digin;
    b[i + 4] = s.digout;
    return n;
}

std::int32_t OdometryUnwrapper::delta15(std::uint16_t now, std::uint16_t last) {
    return static_cast<std::int32_t>((now - last + 0x4000) & 0x7FFF) - 0x4000;
}

void OdometryUnwrapper::update(std::uint16_t xpos, std::uint16_t ypos, double dist_conv) {
    xpos &= 0x7FFF;
    ypos &= 0x7FFF;
    if (have_last_) {
        x_mm_ += delta15(xpos, last_x_) * dist_conv;
        y_mm_ += delta15(ypos, last_y_) * dist_conv;
    } else if (fresh_) {
        // No track yet: the counter is the position since SETO / power-up, read as signed
        // 15-bit so a robot just behind its origin is at -1 mm, not at +27.5 m.
        x_mm_ = delta15(xpos, 0) * dist_conv;
        y_mm_ = delta15(ypos, 0) * dist_conv;
        fresh_ = false;
    }
    have_last_ = true;
    last_x_ = xpos;
    last_y_ = ypos;
}

double theta_rad(std::int16_t theta_units, double angle_conv) {
    double a = theta_units * angle_conv;
    a = std::remainder(a, 2.0 * M_PI);
    if (a <= -M_PI) a += 2.0 * M_PI;
    return a;
}

bool parse_identity(const std::uint8_t* body, std::size_t n, RobotIdentity& out) {
    out = RobotIdentity{};
    char* dst[3] = {out.name, out.robot_class, out.subclass};
    std::size_t i = 1;  // skip the type byte
    for (int f = 0; f < 3; ++f) {
        std::size_t k = 0;
        while (i < n && body[i] != 0) {
            if (k + 1 < sizeof out.name) dst[f][k++] = static_cast<char>(body[i]);
            ++i;
        }
        if (i >= n) return false;  // missing NUL terminator
        ++i;
    }
    return true;
}

}  // namespace hal::p2os
