// The config's INI reader and value quoting (grammar and limits in ini_text.hpp).
#include "firmware/ini_text.hpp"

#include <cstdio>

namespace fw {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

bool is_key_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
}

std::string column_note(const char* what, unsigned byte, std::size_t col) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s 0x%02X at column %zu", what, byte, col + 1);
    return buf;
}

// The length of the UTF-8 sequence at s[i] (1..4), or 0 when it is not valid UTF-8 (overlong
// forms, surrogates and code points over U+10FFFF included).
std::size_t utf8_length(std::string_view s, std::size_t i) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
    const unsigned c = b(0);
    if (c < 0x80) return 1;
    std::size_t n;
    unsigned lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        if (c == 0xE0) lo = 0xA0;
        if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        if (c == 0xF0) lo = 0x90;
        if (c == 0xF4) hi = 0x8F;
    } else
        return 0;
    if (i + n > s.size()) return 0;
    if (b(1) < lo || b(1) > hi) return 0;
    for (std::size_t k = 2; k < n; ++k)
        if (b(k) < 0x80 || b(k) > 0xBF) return 0;
    return n;
}

// Bytes a line may not hold: NUL, control characters but the tab, DEL, and non-UTF-8.
bool check_bytes(std::string_view line, std::string& why) {
    for (std::size_t i = 0; i < line.size();) {
        const unsigned c = static_cast<unsigned char>(line[i]);
        if (c == 0) {
            why = column_note("NUL byte", c, i);
            return false;
        }
        if ((c < 0x20 && c != '\t') || c == 0x7F) {
            why = column_note("control character", c, i);
            return false;
        }
        const std::size_t n = utf8_length(line, i);
        if (n == 0) {
            why = column_note("not UTF-8: byte", c, i);
            return false;
        }
        i += n;
    }
    return true;
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

// s starts after '='. Sets value; false with why on a malformed value.
bool parse_value(std::string_view s, std::string& value, std::string& why) {
    s = trim(s);
    value.clear();
    if (s.empty() || s.front() != '"') {
        // Unquoted: up to an inline comment (';' or '#' after a space or tab).
        for (std::size_t i = 1; i < s.size(); ++i)
            if ((s[i] == ';' || s[i] == '#') && is_space(s[i - 1])) {
                s = s.substr(0, i);
                break;
            }
        if (!s.empty() && (s.front() == ';' || s.front() == '#')) s = {};
        value = std::string(trim(s));
        return true;
    }
    std::size_t i = 1;
    for (;; ++i) {
        if (i >= s.size()) {
            why = "unterminated quoted value (no closing \")";
            return false;
        }
        const char c = s[i];
        if (c == '"') break;
        if (c != '\\') {
            value += c;
            continue;
        }
        if (i + 1 >= s.size()) {
            why = "unterminated quoted value (no closing \")";
            return false;
        }
        const char e = s[++i];
        if (e == '"' || e == '\\') {
            value += e;
        } else if (e == 'x' && i + 2 < s.size() && hex_digit(s[i + 1]) >= 0 && hex_digit(s[i + 2]) >= 0) {
            const int byte = hex_digit(s[i + 1]) * 16 + hex_digit(s[i + 2]);
            if (byte == 0) {
                why = "\\x00 (a NUL byte) in a quoted value";
                return false;
            }
            if (byte > 0x7F) {
                // A lone escaped byte could make the value invalid UTF-8: write such text as itself.
                why = "\\x" + std::string(s.substr(i + 1, 2)) + " in a quoted value: \\xHH is for 01..7F only";
                return false;
            }
            value += static_cast<char>(byte);
            i += 2;
        } else {
            why = std::string("unknown escape \\") + e + " in a quoted value (\\\" \\\\ \\xHH)";
            return false;
        }
    }
    const std::string_view rest = trim(s.substr(i + 1));
    if (!rest.empty() && rest.front() != ';' && rest.front() != '#') {
        why = "text after the closing quote";
        return false;
    }
    return true;
}

}  // namespace

bool parse_ini(const char* name, std::string_view text, IniHandler& handler, std::string& error, int* keys) {
    int count = 0;
    if (keys) *keys = 0;
    auto fail = [&](int line, const std::string& why) {
        error = std::string(name) + ":" + std::to_string(line) + ": " + why;
        return false;
    };
    if (text.size() > kMaxIniBytes)
        return fail(1, "file is " + std::to_string(text.size()) + " bytes, over the maximum of " +
                           std::to_string(kMaxIniBytes));
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
    std::string section, value, why;
    int line_no = 0;
    std::size_t pos = 0;
    while (pos < text.size()) {
        ++line_no;
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        pos = end + 1;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line.size() > kMaxIniLine)
            return fail(line_no, "line is " + std::to_string(line.size()) + " bytes, over the maximum of " +
                                     std::to_string(kMaxIniLine));
        if (!check_bytes(line, why)) return fail(line_no, why);
        const std::string_view t = trim(line);
        if (t.empty() || t.front() == ';' || t.front() == '#') continue;
        if (t.front() == '[') {
            const std::size_t close = t.find(']');
            const std::string_view rest = close == std::string_view::npos ? t : trim(t.substr(close + 1));
            const std::string_view inner = close == std::string_view::npos ? "" : trim(t.substr(1, close - 1));
            bool ok = close != std::string_view::npos && !inner.empty() &&
                      (rest.empty() || rest.front() == ';' || rest.front() == '#');
            for (char c : inner) ok = ok && is_key_char(c);
            if (!ok) return fail(line_no, "syntax error (expected [section], key = value or ; comment)");
            section = std::string(inner);
            continue;
        }
        const std::size_t eq = t.find('=');
        const std::string_view key = eq == std::string_view::npos ? "" : trim(t.substr(0, eq));
        bool ok = !key.empty();
        for (char c : key) ok = ok && is_key_char(c);
        if (!ok) return fail(line_no, "syntax error (expected [section], key = value or ; comment)");
        if (!parse_value(t.substr(eq + 1), value, why)) return fail(line_no, std::string(key) + ": " + why);
        ++count;
        if (!handler.on_value(section, std::string(key), value, why)) return fail(line_no, why);
    }
    if (keys) *keys = count;
    return true;
}

std::string ini_quote(std::string_view v) {
    bool plain = !v.empty() && !is_space(v.front()) && !is_space(v.back()) && v.front() != '"';
    for (char c : v) {
        const unsigned u = static_cast<unsigned char>(c);
        if (c == ';' || c == '#' || c == '\\' || c == '"' || u < 0x20 || u == 0x7F) plain = false;
    }
    if (plain) return std::string(v);
    std::string out = "\"";
    for (char c : v) {
        const unsigned u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (u < 0x20 || u == 0x7F) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02X", u);
            out += buf;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

}  // namespace fw
