// SIP parsing (full, short, sonar), odometry unwrapping across the 15-bit wrap, identity reply.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/sip.hpp"

using namespace hal::p2os;

namespace {
Sip sample() {
    Sip s;
    s.type = kSipMoving;
    s.xpos = 32000;
    s.ypos = 5;
    s.theta = -1024;
    s.left_vel = -120;
    s.right_vel = 250;
    s.battery_dv = 127;
    s.stall_bumpers = 0x0101 | (0x05 << 1) | (0x12 << 9);
    s.control = 77;
    s.flags = 0x0001;
    s.compass = 45;
    s.sonar_count = 3;
    for (int i = 0; i < 3; ++i) {
        s.sonar_number[i] = static_cast<std::uint8_t>(i + 4);
        s.sonar_range[i] = static_cast<std::uint16_t>(1000 + i);
    }
    s.timer = 0xBEEF;
    s.analog = 1;
    s.digin = 2;
    s.digout = 3;
    return s;
}
}  // namespace

TEST(P2osSip, ParsesEveryFieldOfAnEncodedSip) {
    std::uint8_t body[kMaxCount];
    const Sip in = sample();
    const std::size_t n = encode_sip_body(in, body, sizeof body);
    ASSERT_EQ(n, 20u + 9 + 5);
    Sip out;
    ASSERT_EQ(parse_sip(body, n, out), SipStatus::ok);
    EXPECT_EQ(out.xpos, 32000);
    EXPECT_EQ(out.ypos, 5);
    EXPECT_EQ(out.theta, -1024);
    EXPECT_EQ(out.left_vel, -120);
    EXPECT_EQ(out.right_vel, 250);
    EXPECT_EQ(out.battery_dv, 127);
    EXPECT_TRUE(out.left_stall());
    EXPECT_TRUE(out.right_stall());
    EXPECT_EQ(out.rear_bumpers(), 0x05);
    EXPECT_EQ(out.front_bumpers(), 0x12);
    EXPECT_EQ(out.control, 77);
    EXPECT_TRUE(out.motors_enabled());
    EXPECT_EQ(out.compass, 45);
    ASSERT_EQ(out.sonar_count, 3);
    EXPECT_EQ(out.sonar_number[2], 6);
    EXPECT_EQ(out.sonar_range[2], 1002);
    EXPECT_TRUE(out.has_timer);
    EXPECT_EQ(out.timer, 0xBEEF);
    EXPECT_EQ(out.digout, 3);
}

TEST(P2osSip, ToleratesSipsThatEndEarly) {
    std::uint8_t body[kMaxCount];
    const std::size_t n = encode_sip_body(sample(), body, sizeof body);
    Sip out;
    EXPECT_EQ(parse_sip(body, 11, out), SipStatus::too_short);
    ASSERT_EQ(parse_sip(body, 12, out), SipStatus::ok);
    EXPECT_EQ(out.battery_dv, 127);
    EXPECT_FALSE(out.has_stall);
    EXPECT_FALSE(out.has_flags);
    ASSERT_EQ(parse_sip(body, 25, out), SipStatus::ok);  // inside the sonar list
    EXPECT_TRUE(out.has_compass);
    EXPECT_EQ(out.sonar_count, 1);
    EXPECT_FALSE(out.has_timer);
    ASSERT_EQ(parse_sip(body, n, out), SipStatus::ok);
    EXPECT_TRUE(out.has_timer);
}

TEST(P2osSip, RejectsOtherTypesAndTooManySonars) {
    std::uint8_t body[kMaxCount];
    Sip s = sample();
    std::size_t n = encode_sip_body(s, body, sizeof body);
    Sip out;
    body[0] = 0x20;
    EXPECT_EQ(parse_sip(body, n, out), SipStatus::not_sip);
    body[0] = kSipStopped;
    body[19] = kMaxSonars + 1;
    EXPECT_EQ(parse_sip(body, n, out), SipStatus::too_many_sonars);
}

TEST(P2osSip, OdometryUnwrapsThe15BitCounter) {
    OdometryUnwrapper o;
    o.update(32700, 0, 1.0);  // first SIP: read as signed 15 bit -> -68
    EXPECT_DOUBLE_EQ(o.x_mm(), -68.0);
    o.update(32767, 0, 1.0);
    o.update(10, 0, 1.0);     // wrapped forward: +11
    EXPECT_DOUBLE_EQ(o.x_mm(), -68.0 + 67 + 11);
    o.update(32760, 32760, 1.0);  // wrapped backward: -18; y -8
    EXPECT_DOUBLE_EQ(o.x_mm(), -8.0);
    EXPECT_DOUBLE_EQ(o.y_mm(), -8.0);
    // Driving 100 m forward in steps of 300 units crosses the wrap many times.
    OdometryUnwrapper d;
    std::uint32_t raw = 0;
    d.update(0, 0, 0.84);
    for (int i = 0; i < 400; ++i) {
        raw += 300;
        d.update(static_cast<std::uint16_t>(raw & 0x7FFF), 0, 0.84);
    }
    EXPECT_NEAR(d.x_mm(), 400 * 300 * 0.84, 1e-6);
}

TEST(P2osSip, RebaseKeepsPositionAndIgnoresTheJump) {
    OdometryUnwrapper o;
    o.update(100, 200, 1.0);
    o.rebase();
    o.update(5000, 6000, 1.0);
    EXPECT_DOUBLE_EQ(o.x_mm(), 100);
    o.update(5010, 6000, 1.0);
    EXPECT_DOUBLE_EQ(o.x_mm(), 110);
    EXPECT_DOUBLE_EQ(o.y_mm(), 200);
}

TEST(P2osSip, ThetaIsNormalised) {
    EXPECT_NEAR(theta_rad(1024, 0.001534), 1024 * 0.001534, 1e-12);
    EXPECT_NEAR(theta_rad(-2047, 0.001534), -2047 * 0.001534, 1e-12);
    const double a = theta_rad(3000, 0.001534);
    EXPECT_GT(a, -M_PI);
    EXPECT_LE(a, M_PI);
    EXPECT_NEAR(a, 3000 * 0.001534 - 2 * M_PI, 1e-9);
}

TEST(P2osSip, ParsesIdentityStrings) {
    const std::uint8_t body[] = {2, 'b', 'o', 'b', 0, 'P', 'i', 'o', 'n', 'e', 'e', 'r', 0,
                                 'p', '2', 'd', 'x', 0};
    RobotIdentity id;
    ASSERT_TRUE(parse_identity(body, sizeof body, id));
    EXPECT_STREQ(id.name, "bob");
    EXPECT_STREQ(id.robot_class, "Pioneer");
    EXPECT_STREQ(id.subclass, "p2dx");
    EXPECT_FALSE(parse_identity(body, sizeof body - 1, id));
}
