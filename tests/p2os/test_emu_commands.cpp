// The emulator against the P2OS command table on simulated time (no device): every command's
// response in the manual's units, signs and limits; position modes reaching their goals under
// the limits and replaced by velocity commands; CONFIG, ENCODER and IO packets; diagnostics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "hal/p2os/config_packet.hpp"
#include "tests/p2os/emu_harness.hpp"

using namespace p2os_test;

namespace {
double deg(double rad) { return rad * 180.0 / M_PI; }
double sip_heading_deg(const Sip& s) { return deg(theta_rad(s.theta, P2dxParams{}.angle_conv)); }
}  // namespace

TEST(EmuCommands, SyncIdentityAndOpenStartsSipsEvery100ms) {
    EmuHarness h;
    h.emu.step(h.t);
    h.cmd(kSync0);
    h.cmd(kSync1);
    h.cmd(kSync2);
    ASSERT_EQ(h.out.size(), 3u);
    EXPECT_EQ(h.out[0].body, std::vector<std::uint8_t>{kSync0});
    EXPECT_EQ(h.out[1].body, std::vector<std::uint8_t>{kSync1});
    h.keepalive = false;  // a PULSE here would be a SYNC0 and restart the handshake
    RobotIdentity id;
    ASSERT_TRUE(parse_identity(h.out[2].body.data(), h.out[2].body.size(), id));
    EXPECT_STREQ(id.robot_class, "Pioneer");
    EXPECT_STREQ(id.subclass, "p2dx");
    h.run(500'000);
    EXPECT_EQ(h.of_type(kSipStopped).size(), 0u) << "no SIP before OPEN";
    h.cmd(kOpen);
    h.run(1'000'000);
    EXPECT_NEAR(static_cast<double>(h.of_type(kSipStopped).size()), 10, 1);
    EXPECT_FALSE(h.emu.motors_enabled()) << "motors are off after OPEN";
    EXPECT_EQ(h.last_sip().flags & 1, 0);
}

TEST(EmuCommands, VelRvelUnitsSignsAndSetvSetrvLimits) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kVel, 300);
    h.cmd_int(kRVel, -20);
    h.run(2'000'000);  // 300 mm/s at 300 mm/s2: there after 1 s
    Sip s = h.last_sip();
    EXPECT_EQ(s.type, kSipMoving);
    EXPECT_NEAR((s.left_vel + s.right_vel) / 2.0, 300, 1);
    // RVEL -20: clockwise, the right wheel slower; 20 deg/s over the 357 mm track.
    EXPECT_NEAR(s.right_vel - s.left_vel, -20 * M_PI / 180 * 357.1, 2);
    EXPECT_LT(h.emu.pose().theta_rad, 0);
    EXPECT_GT(h.emu.pose().x_mm, 0);
    h.cmd_int(kSetV, 200);
    h.cmd_int(kVel, 500);
    h.run(2'000'000);
    EXPECT_NEAR(h.emu.pose().trans_mm_s, 200, 0.5) << "VEL is capped by SETV";
    h.cmd_int(kSetV, 5000);
    EXPECT_EQ(h.emu.max_trans_mm_s(), 750) << "SETV is capped by TransVelTop";
    h.cmd_int(kSetRV, 30);
    h.cmd_int(kRVel, 90);
    h.run(1'500'000);
    EXPECT_NEAR(h.emu.pose().rot_deg_s, 30, 0.1);
    h.cmd_int(kRotate, -10);  // ROTATE: rotational velocity, as RVEL
    h.run(1'000'000);
    EXPECT_NEAR(h.emu.pose().rot_deg_s, -10, 0.1);
}

TEST(EmuCommands, SetaSetraSetTheRampsCappedAtTheTopValues) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kSetA, 100);
    h.cmd_int(kSetA, -200);
    h.cmd_int(kSetRA, 50);
    h.cmd_int(kSetRA, -5000);
    EXPECT_EQ(h.emu.trans_accel_mm_s2(), 100);
    EXPECT_EQ(h.emu.trans_decel_mm_s2(), 200);
    EXPECT_EQ(h.emu.rot_accel_deg_s2(), 50);
    EXPECT_EQ(h.emu.rot_decel_deg_s2(), 100) << "capped at the top rotational acceleration";
    h.cmd_int(kVel, 400);
    h.run(1'000'000);
    EXPECT_NEAR(h.emu.pose().trans_mm_s, 100, 1) << "100 mm/s2 for 1 s";
    h.run(3'000'000);
    h.cmd_int(kVel, 0);
    h.run(1'000'000);
    EXPECT_NEAR(h.emu.pose().trans_mm_s, 200, 1) << "400 -> 200 at 200 mm/s2 in 1 s";
}

TEST(EmuCommands, HeadReachesTheAbsoluteHeadingUnderTheLimitsAndSipControlCarriesIt) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kSetRV, 50);
    h.cmd_int(kHead, 90);
    EXPECT_TRUE(h.emu.heading_active());
    double peak = 0;
    for (int i = 0; i < 400; ++i) {  // 4 s
        h.run(10'000);
        peak = std::fmax(peak, std::fabs(h.emu.pose().rot_deg_s));
    }
    EXPECT_NEAR(deg(h.emu.pose().theta_rad), 90, 1.0);
    EXPECT_LE(peak, 50 + 1e-9) << "SETRV caps the turn";
    EXPECT_GT(peak, 45) << "and the turn uses it";
    EXPECT_NEAR(std::fabs(h.emu.pose().rot_deg_s), 0, 1e-9) << "holds at the goal";
    const Sip s = h.last_sip();
    EXPECT_NEAR(sip_heading_deg(s), 90, 1.0);
    ASSERT_TRUE(s.has_control);
    EXPECT_NEAR(deg(s.control * P2dxParams{}.angle_conv), 90, 0.1) << "control = heading setpoint";
    // DHEAD: relative to the heading now; DCHEAD: relative to the setpoint.
    h.cmd_int(kDHead, -45);
    h.run(3'000'000);
    EXPECT_NEAR(deg(h.emu.pose().theta_rad), 45, 1.0);
    h.cmd_int(kDcHead, -50);
    h.run(3'000'000);
    EXPECT_NEAR(deg(h.emu.pose().theta_rad), -5, 1.0);
    EXPECT_NEAR(deg(h.emu.heading_goal_rad()), -5, 0.2) << "the old setpoint -50";
}

TEST(EmuCommands, HeadTakesTheShortWayAndRvelReplacesIt) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kHead, 200);  // = -160: clockwise is shorter
    h.run(300'000);
    EXPECT_LT(h.emu.pose().rot_deg_s, 0);
    h.cmd_int(kRVel, 10);
    EXPECT_FALSE(h.emu.heading_active()) << "RVEL takes the rotation back to velocity mode";
    h.run(2'000'000);
    EXPECT_NEAR(h.emu.pose().rot_deg_s, 10, 0.1);
}

TEST(EmuCommands, MoveTravelsTheDistanceUnderTheLimitsAndVelReplacesIt) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kSetV, 250);
    h.cmd_int(kMove, 600);
    double peak = 0;
    for (int i = 0; i < 500; ++i) {
        h.run(10'000);
        peak = std::fmax(peak, h.emu.pose().trans_mm_s);
    }
    EXPECT_NEAR(h.emu.pose().x_mm, 600, 2);
    EXPECT_NEAR(h.emu.pose().y_mm, 0, 1e-6);
    EXPECT_LE(peak, 250 + 1e-9);
    EXPECT_GT(peak, 240);
    h.cmd_int(kMove, -300);  // backwards, from where it stands
    h.run(5'000'000);
    EXPECT_NEAR(h.emu.pose().x_mm, 300, 2);
    h.cmd_int(kMove, 2000);
    h.run(1'000'000);
    h.cmd_int(kVel, 0);
    EXPECT_FALSE(h.emu.move_active());
    h.run(2'000'000);
    EXPECT_LT(h.emu.pose().x_mm, 900) << "VEL 0 stopped the move short";
    EXPECT_EQ(h.emu.pose().trans_mm_s, 0);
}

TEST(EmuCommands, StopDeceleratesEStopStopsAtOnceMotorsStayEnabled) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kVel, 600);
    h.run(3'000'000);
    h.cmd(kStop);
    h.run(100'000);
    EXPECT_NEAR(h.emu.pose().trans_mm_s, 540, 2) << "STOP: 600 mm/s2 decel";
    EXPECT_TRUE(h.emu.motors_enabled());
    h.cmd_int(kVel, 600);
    h.run(3'000'000);
    h.cmd(kEStop);
    h.run(2000);
    EXPECT_EQ(h.emu.pose().trans_mm_s, 0) << "E_STOP overrides the deceleration";
    EXPECT_TRUE(h.emu.motors_enabled());
}

TEST(EmuCommands, EnableSetoVel2AndTheWatchdog) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kEnable, 0);
    h.cmd_int(kVel, 300);
    h.run(1'000'000);
    EXPECT_EQ(h.emu.pose().trans_mm_s, 0) << "motors disabled";
    h.cmd_int(kEnable, 1);
    h.run(1'500'000);
    EXPECT_GT(h.emu.pose().x_mm, 50);
    h.cmd(kSetO);
    EXPECT_EQ(h.emu.pose().x_mm, 0);
    std::uint8_t b[12];
    h.put(b, encode_vel2(b, sizeof b, -10, 10));  // wheels -200 / +200 mm/s
    EXPECT_NEAR(h.emu.trans_setpoint_mm_s(), 0, 1e-9);
    EXPECT_NEAR(h.emu.rot_setpoint_deg_s(), 400 / 357.14 * 180 / M_PI, 0.05);
    h.keepalive = false;
    h.run(1'900'000);
    EXPECT_FALSE(h.emu.watchdog_tripped());
    h.run(1'100'000);  // no command for 2 s: the watchdog stops the drives (at the decel)
    EXPECT_TRUE(h.emu.watchdog_tripped());
    EXPECT_EQ(h.emu.pose().rot_deg_s, 0);
}

TEST(EmuCommands, ConfigAnswersTheLayoutWithTheLimitsAsSet) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kSetV, 400);
    h.cmd_int(kSetRV, 60);
    h.cmd_int(kSetA, 250);
    h.cmd_int(kSetRA, -80);
    const std::size_t from = h.out.size();
    h.cmd(kConfig);
    const auto c = h.of_type(kConfigPacket, from);
    ASSERT_EQ(c.size(), 1u);
    RobotConfigPacket p;
    ASSERT_TRUE(parse_config_body(c[0].body.data(), c[0].body.size(), p));
    EXPECT_EQ(p.fields, kConfigFields);
    EXPECT_STREQ(p.robot_type, "Pioneer");
    EXPECT_STREQ(p.subtype, "p2dx");
    EXPECT_STREQ(p.serial, "SIM");
    EXPECT_STREQ(p.name, "emu-p2dx");
    EXPECT_EQ(p.trans_vel_top, 750);
    EXPECT_EQ(p.rot_vel_top, 100);
    EXPECT_EQ(p.trans_vel_max, 400);
    EXPECT_EQ(p.rot_vel_max, 60);
    EXPECT_EQ(p.trans_acc, 250);
    EXPECT_EQ(p.trans_decel, 600);
    EXPECT_EQ(p.rot_acc, 100);
    EXPECT_EQ(p.rot_decel, 80);
    EXPECT_EQ(p.sip_cycle_ms, 100);
    EXPECT_EQ(p.watchdog_ms, 2000);
    EXPECT_EQ(p.host_baud, 0);
    EXPECT_EQ(p.reset_baud, 2);
    EXPECT_EQ(p.front_sonar, 1);
    EXPECT_EQ(p.rear_sonar, 1);
    EXPECT_EQ(p.sonar_cycle_ms, 40);
}

TEST(EmuCommands, ConfigPacketRoundTripAndOlderFirmwarePrefixes) {
    RobotConfigPacket a;
    std::snprintf(a.name, sizeof a.name, "bench");
    a.trans_vel_max = 1234;
    a.rot_kp = 77;
    a.drift_factor = -5;
    a.ticks_mm = 99;
    std::uint8_t body[kMaxCount];
    const std::size_t n = encode_config_body(a, body, sizeof body);
    ASSERT_GT(n, 0u);
    ASSERT_LE(n, kMaxCount - 2);
    RobotConfigPacket b;
    ASSERT_TRUE(parse_config_body(body, n, b));
    EXPECT_EQ(b.fields, kConfigFields);
    EXPECT_STREQ(b.name, "bench");
    EXPECT_EQ(b.trans_vel_max, 1234);
    EXPECT_EQ(b.rot_kp, 77);
    EXPECT_EQ(b.drift_factor, -5);
    EXPECT_EQ(b.ticks_mm, 99);
    EXPECT_STREQ(b.firmware_version, a.firmware_version);
    // A prefix that ends after the decelerations still gives the limits; one that ends before
    // them is no use.
    std::size_t cut = n;
    RobotConfigPacket c;
    while (cut > 1 && parse_config_body(body, cut, c)) --cut;
    EXPECT_EQ(c.fields, 32) << "fails first when TransDecel is missing";
    ASSERT_TRUE(parse_config_body(body, cut + 1, c));
    EXPECT_EQ(c.trans_vel_max, 1234);
    EXPECT_FALSE(parse_config_body(body, 0, c));
    body[0] = 0x32;
    EXPECT_FALSE(parse_config_body(body, n, c));
}

TEST(EmuCommands, EncoderStreamFollowsTheWheels) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kEncoder, 1);
    h.cmd_int(kVel, 300);
    h.run(2'000'000);
    const auto e = h.of_type(kEncoderPacket);
    ASSERT_GE(e.size(), 18u);
    ASSERT_EQ(e.back().body.size(), 9u);
    auto get32 = [](const std::uint8_t* p) {
        return static_cast<std::int32_t>(p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24));
    };
    const std::int32_t l = get32(e.back().body.data() + 1), r = get32(e.back().body.data() + 5);
    EXPECT_EQ(l, r);
    EXPECT_NEAR(l / 128.0, h.emu.pose().x_mm, 35) << "128 ticks per mm (CONFIG TicksMM)";
    h.cmd_int(kEncoder, 0);
    const std::size_t from = h.out.size();
    h.run(500'000);
    EXPECT_EQ(h.of_type(kEncoderPacket, from).size(), 0u);
}

TEST(EmuCommands, IoRequestDigoutAndAcceptedCommands) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kDigOut, 0x0F05);  // outputs 0-3 selected, 0 and 2 set
    h.cmd_int(kDigOut, 0x0102);  // output 0 selected, cleared (bit 1 not selected: ignored)
    EXPECT_EQ(h.emu.digout(), 0x04);
    h.cmd_int(kIoRequest, 1);
    h.run(500'000);
    const auto io = h.of_type(kIoPacket);
    ASSERT_EQ(io.size(), 1u) << "1 = a single packet";
    EXPECT_EQ(io[0].body[4], 0x04);
    EXPECT_EQ(h.last_sip().digout, 0x04);
    h.cmd_int(kBumpStall, 3);
    EXPECT_EQ(h.emu.bumpstall(), 3);
    h.cmd_str(kSay, "\x05\x40", 2);
    h.cmd_int(kGripper, 1);
    h.cmd_int(kBatteryInfo, 1);
    h.cmd_int(kHostBaud, 2);  // no pty: nothing to switch, but taken
    EXPECT_EQ(h.emu.counters().unsupported, 0u);
    EXPECT_EQ(h.emu.counters().bad_args, 0u);
}

TEST(EmuCommands, UnsupportedAndMalformedAreCountedAndLoggedWithTheirBytesRateLimited) {
    EmuHarness h;
    char buf[16384] = {};
    std::FILE* f = fmemopen(buf, sizeof buf - 1, "w");
    ASSERT_NE(f, nullptr);
    h.emu.set_log(f, false);
    h.connect();
    for (int i = 0; i < 50; ++i) h.cmd(99);
    h.cmd(kVel);  // no argument
    std::fflush(f);
    EXPECT_EQ(h.emu.counters().unsupported, 50u);
    EXPECT_EQ(h.emu.counters().bad_args, 1u);
    EXPECT_EQ(h.emu.counters().cmd_count[99], 50u);
    EXPECT_EQ(h.emu.counters().log_suppressed, 51u - PioneerEmulator::kLogPerSecond);
    const std::string log(buf);
    EXPECT_NE(log.find("unsupported command 99 (?), body: 63"), std::string::npos) << log;
    h.run(1'100'000);
    h.cmd(98);
    std::fflush(f);
    EXPECT_NE(std::string(buf).find("command 98"), std::string::npos) << "a new second logs again";
    std::fclose(f);
}

TEST(EmuCommands, LogPacketsDecodesBothDirections) {
    EmuHarness h;
    char buf[32768] = {};
    std::FILE* f = fmemopen(buf, sizeof buf - 1, "w");
    ASSERT_NE(f, nullptr);
    h.emu.set_log(f, true);
    h.connect();
    h.cmd_int(kVel, -300);
    h.run(150'000);
    std::fflush(f);
    const std::string log(buf);
    EXPECT_NE(log.find("<- VEL -300 | 0B 1B 2C 01"), std::string::npos) << log;
    EXPECT_NE(log.find("-> SYNC2"), std::string::npos);
    EXPECT_NE(log.find("-> SIP("), std::string::npos);
    std::fclose(f);
}

TEST(EmuCommands, OlderFirmwareWithoutConfigIgnoresIt) {
    EmulatorConfig ec;
    ec.answers_config = false;
    EmuHarness h(ec);
    h.connect();
    h.cmd(kConfig);
    h.run(200'000);
    EXPECT_EQ(h.of_type(kConfigPacket).size(), 0u);
    EXPECT_EQ(h.emu.counters().unsupported, 1u);
}
