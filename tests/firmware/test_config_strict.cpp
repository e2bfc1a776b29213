// The config reader held to a security reviewer's standard: lines of any length up to the
// documented maximum read whole (never split), bytes that cannot be config text refused with
// FILE:LINE and column, non-files refused, an empty config refused, quoted values, and
// --print-config round-tripping every key with awkward values.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "firmware/config.hpp"
#include "firmware/ini_text.hpp"

namespace {

struct Result {
    bool ok;
    std::string error;
    fw::Config cfg;
};

Result load(const std::string& text, bool allow_empty = false) {
    Result r;
    r.ok = fw::load_config_text("test.ini", text, r.cfg, r.error, allow_empty);
    return r;
}

std::string printed(const fw::Config& c) {
    char* buf = nullptr;
    std::size_t n = 0;
    std::FILE* f = open_memstream(&buf, &n);
    fw::print_config_reference(f, c);
    std::fclose(f);
    std::string s(buf, n);
    std::free(buf);
    return s;
}

// Every (section, key) -> value of a text, in file order, as the reader sees them.
struct Collect final : fw::IniHandler {
    std::vector<std::pair<std::string, std::string>> keys;  // "section.key", value
    bool on_value(const std::string& s, const std::string& k, const std::string& v, std::string&) override {
        keys.emplace_back(s + "." + k, v);
        return true;
    }
};

Collect collect(const std::string& text) {
    Collect c;
    std::string err;
    EXPECT_TRUE(fw::parse_ini("printed.ini", text, c, err)) << err;
    return c;
}

TEST(ConfigLines, ALongCommentIsOneLineNotASetting) {
    // inih split this line at 199 bytes and took the tail as a setting.
    const std::string comment = "; " + std::string(197, 'x') + " period_us = 20000";
    const Result r = load("[loop]\n" + comment + "\ncycles = 3\n");
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.cfg.loop.period_us, 58824);
    EXPECT_EQ(r.cfg.loop.cycles, 3);
}

TEST(ConfigLines, ErrorsNameTheirLineAfterLongLines) {
    const std::string longc = "; " + std::string(900, 'c') + "\n";
    const Result r = load(longc + "[loop]\n" + longc + "period_us = fast\n");
    EXPECT_EQ(r.error, "test.ini:4: [loop] period_us = \"fast\": not an integer");
}

TEST(ConfigLines, ALongValueIsReadWhole) {
    const std::string port = "/dev/serial/by-id/" + std::string(700, 'p');
    const Result r = load("[robot]\nport = " + port + "   ; a comment after it\n");
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.cfg.robot.port, port);
}

TEST(ConfigLines, LinesOverTheMaximumAreRefusedWithTheirLine) {
    const std::string at_max = "; " + std::string(fw::kMaxIniLine - 2, 'a');
    EXPECT_TRUE(load("[loop]\n" + at_max + "\ncycles = 1\n").ok);
    const Result r = load("[loop]\ncycles = 1\n" + at_max + "b\n");
    EXPECT_EQ(r.error, "test.ini:3: line is 4097 bytes, over the maximum of 4096");
}

TEST(ConfigLines, TextValuesOverTheirMaximumAreRefused) {
    const Result r = load("[robot]\nport = /" + std::string(fw::kMaxTextValue, 'x') + "\n");
    EXPECT_EQ(r.error.rfind("test.ini:2: [robot] port = ", 0), 0u) << r.error;
    EXPECT_NE(r.error.find("longer than 1024 bytes"), std::string::npos) << r.error;
}

TEST(ConfigBytes, ANulByteIsRefusedWithLineAndColumn) {
    const std::string text("[loop]\ncycles = 2\0period_us = 1\n", 31);
    const Result r = load(text);
    EXPECT_EQ(r.error, "test.ini:2: NUL byte 0x00 at column 11");
}

TEST(ConfigBytes, ControlCharactersAndNonUtf8AreRefused) {
    EXPECT_EQ(load("[loop]\ncycles = 2\x1b[0m\n").error, "test.ini:2: control character 0x1B at column 11");
    EXPECT_EQ(load("[loop]\ncycles = 2\rperiod_us = 1\n").error, "test.ini:2: control character 0x0D at column 11");
    EXPECT_EQ(load("[robot]\nport = /dev/\xff\n").error, "test.ini:2: not UTF-8: byte 0xFF at column 13");
    EXPECT_EQ(load("[robot]\nport = /dev/\xc0\xaf\n").error, "test.ini:2: not UTF-8: byte 0xC0 at column 13");
    EXPECT_EQ(load("[robot]\nport = /dev/\xed\xa0\x80\n").error, "test.ini:2: not UTF-8: byte 0xED at column 13");
}

TEST(ConfigBytes, CrlfTabsAndAByteOrderMarkAreFine) {
    const Result r = load("\xEF\xBB\xBF[loop]\r\n\tcycles\t=\t7\t; tabbed\r\n[robot]\r\nport = /dev/tty\xc3\xbc\r\n");
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.cfg.loop.cycles, 7);
    EXPECT_EQ(r.cfg.robot.port, "/dev/tty\xc3\xbc");
}

TEST(ConfigEmpty, AConfigWithoutAnyKeyIsRefusedUnlessDefaultsAreAsked) {
    for (const char* text : {"", "\n\n", "; nothing but comments\n# and this\n", "[loop]\n[robot]\n"}) {
        const Result r = load(text);
        EXPECT_FALSE(r.ok) << text;
        EXPECT_EQ(r.error, "test.ini: empty config (no key = value line); give --defaults to run on the "
                           "built-in defaults");
        EXPECT_TRUE(load(text, true).ok) << text;
    }
}

TEST(ConfigQuoting, QuotedValuesKeepCommentCharactersSpacesAndEscapes) {
    const Result r = load("[robot]\nport = \"/dev/a ; b # c\"   ; the comment\n"
                          "[camera]\ndevice = \"  spaced \\\"q\\\" back\\\\slash \\x41\"\n");
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.cfg.robot.port, "/dev/a ; b # c");
    EXPECT_EQ(r.cfg.camera.device, "  spaced \"q\" back\\slash A");
}

TEST(ConfigQuoting, MalformedQuotesAreRefusedWithTheirLine) {
    EXPECT_EQ(load("[robot]\nport = \"/dev/tty\n").error,
              "test.ini:2: port: unterminated quoted value (no closing \")");
    EXPECT_EQ(load("[robot]\nport = \"/dev/tty\\\"\n").error,
              "test.ini:2: port: unterminated quoted value (no closing \")");
    EXPECT_EQ(load("[robot]\nport = \"/dev/\\q\"\n").error,
              "test.ini:2: port: unknown escape \\q in a quoted value (\\\" \\\\ \\xHH)");
    EXPECT_EQ(load("[robot]\nport = \"a\\x00b\"\n").error, "test.ini:2: port: \\x00 (a NUL byte) in a quoted value");
    // Found by fuzz_ini: "\x82" decoded to a lone UTF-8 continuation byte that --print-config
    // then wrote raw, and the printed config did not read back.
    EXPECT_EQ(load("[robot]\nport = \"a\\x82\"\n").error,
              "test.ini:2: port: \\x82 in a quoted value: \\xHH is for 01..7F only");
    EXPECT_EQ(load("[robot]\nport = \"/dev/tty\" extra\n").error, "test.ini:2: port: text after the closing quote");
    EXPECT_EQ(load("[robot]\nport = \"\"\n").error, "test.ini:2: [robot] port = \"\": empty");
}

TEST(ConfigQuoting, PlainValuesAreLeftAloneAndOthersQuoted) {
    EXPECT_EQ(fw::ini_quote("/dev/ttyS0"), "/dev/ttyS0");
    EXPECT_EQ(fw::ini_quote("caf\xc3\xa9 a=b [x]"), "caf\xc3\xa9 a=b [x]");
    EXPECT_EQ(fw::ini_quote(";"), "\";\"");
    EXPECT_EQ(fw::ini_quote("a#b"), "\"a#b\"");
    EXPECT_EQ(fw::ini_quote(" lead"), "\" lead\"");
    EXPECT_EQ(fw::ini_quote(""), "\"\"");
    EXPECT_EQ(fw::ini_quote("q\"\\"), "\"q\\\"\\\\\"");
    EXPECT_EQ(fw::ini_quote("\t\x01"), "\"\\x09\\x01\"");
}

TEST(ConfigFiles, DirectoriesDevicesAndFifosAreRefusedByName) {
    fw::Config c;
    std::string err;
    EXPECT_FALSE(fw::load_config("/tmp", c, err, true));
    EXPECT_EQ(err, "/tmp: is a directory, not a file");
    EXPECT_FALSE(fw::load_config("/dev/null", c, err, true));
    EXPECT_EQ(err, "/dev/null: is a character device, not a regular file");
    const std::string fifo = "/tmp/soccer-config-fifo-" + std::to_string(getpid());
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_FALSE(fw::load_config(fifo.c_str(), c, err, true));  // and returns: no blocking open
    EXPECT_EQ(err, fifo + ": is a FIFO, not a regular file");
    unlink(fifo.c_str());
}

TEST(ConfigFiles, AFileOverTheMaximumIsRefusedUnread) {
    const std::string path = "/tmp/soccer-config-big-" + std::to_string(getpid());
    {
        std::ofstream out(path);
        const std::string line = "; " + std::string(1000, 'x') + "\n";
        for (std::size_t n = 0; n <= fw::kMaxIniBytes; n += line.size()) out << line;
    }
    fw::Config c;
    std::string err;
    EXPECT_FALSE(fw::load_config(path.c_str(), c, err));
    EXPECT_NE(err.find(path + ": file is "), std::string::npos) << err;
    EXPECT_NE(err.find("bytes, over the maximum of 1048576"), std::string::npos) << err;
    unlink(path.c_str());
}

// The printed reference, read back, prints the same again: every key, whatever its type.
TEST(PrintConfig, EveryKeyIsAFixedPointOfPrintThenRead) {
    const std::string first = printed(fw::Config{});
    const Result r = load(first);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(printed(r.cfg), first);
    EXPECT_GT(collect(first).keys.size(), 100u);
}

// Awkward values through every key that takes text; each must read back exactly.
TEST(PrintConfig, EveryTextKeyRoundTripsAwkwardValues) {
    const std::vector<std::string> awkward = {
        "/dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A9GJ3KLM-if00-port0-Pioneer-2DX-robot-base-serial-link-2024",
        ";", "#", "a ; b # c", "x;y#z", " leading and trailing ", "with \"quotes\"", "back\\slash\\",
        "\"", "caf\xc3\xa9 \xe2\x9a\xbd \xe7\x90\x83", "= [section] =", "tab\there",
        "/dev/v4l/by-path/pci-0000:00:14.0-usb-0:2:1.0-video-index0"};
    const std::string base = printed(fw::Config{});
    const Collect all = collect(base);
    int text_keys = 0;
    for (const auto& [id, unused] : all.keys) {
        const std::string section = id.substr(0, id.find('.')), key = id.substr(id.find('.') + 1);
        // A key takes text when it accepts a value no number or name would be.
        if (!load("[" + section + "]\n" + key + " = \"" + std::string("text value") + "\"\n").ok) continue;
        ++text_keys;
        for (const std::string& v : awkward) {
            const Result r = load("[" + section + "]\n" + key + " = " + fw::ini_quote(v) + "\n");
            ASSERT_TRUE(r.ok) << id << " = " << v << ": " << r.error;
            const std::string out = printed(r.cfg);
            const Collect back = collect(out);
            bool found = false;
            for (const auto& [id2, v2] : back.keys)
                if (id2 == id) {
                    EXPECT_EQ(v2, v) << id;
                    found = true;
                }
            EXPECT_TRUE(found) << id;
            const Result again = load(out);
            ASSERT_TRUE(again.ok) << again.error;
            EXPECT_EQ(printed(again.cfg), out) << id << " = " << v;
        }
    }
    // port, device, avoid_model, avoid_collision_label at least
    EXPECT_GE(text_keys, 4);
}

}  // namespace
