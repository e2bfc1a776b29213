// CSV and JSON Lines syntax of the trial rows (row_codec.hpp).
#include "tools/expt/row_codec.hpp"

#include <cstdio>

namespace expt::codec {
namespace {

struct JsonCursor {
    const std::string& s;
    std::size_t i = 0;
    void ws() { while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i; }
    bool eat(char c) { ws(); if (i < s.size() && s[i] == c) { ++i; return true; } return false; }
};

bool json_parse_string(JsonCursor& c, std::string& out, std::string& why) {
    if (!c.eat('"')) return why = "expected a string", false;
    out.clear();
    while (c.i < c.s.size() && c.s[c.i] != '"') {
        char ch = c.s[c.i++];
        if (static_cast<unsigned char>(ch) < 0x20) return why = "control character in a string", false;
        if (ch != '\\') { out += ch; continue; }
        if (c.i >= c.s.size()) break;
        const char e = c.s[c.i++];
        switch (e) {
            case '"': case '\\': case '/': out += e; break;
            case 'n': out += '\n'; break;
            case 't': out += '\t'; break;
            case 'r': out += '\r'; break;
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'u': {
                if (c.i + 4 > c.s.size()) return why = "short \\u escape", false;
                char* end = nullptr;
                const std::string hex = c.s.substr(c.i, 4);
                const long v = std::strtol(hex.c_str(), &end, 16);
                if (*end || v >= 0x80) return why = "\\u escape beyond ASCII", false;
                out += static_cast<char>(v);
                c.i += 4;
                break;
            }
            default: return why = std::string("bad escape \\") + e, false;
        }
    }
    if (c.i >= c.s.size()) return why = "unterminated string", false;
    ++c.i;
    return true;
}

}  // namespace

// ---- CSV (RFC 4180 quoting; rows never hold a line break) ----
std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\r\n") == std::string::npos && (s.empty() || (s.front() != ' ' && s.back() != ' '))) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

bool csv_split(const std::string& line, std::vector<std::string>& out, std::string& why) {
    out.clear();
    std::string cur;
    std::size_t i = 0;
    for (;;) {
        cur.clear();
        if (i < line.size() && line[i] == '"') {
            ++i;
            for (;;) {
                if (i >= line.size()) return why = "unterminated quoted field", false;
                if (line[i] == '"') {
                    if (i + 1 < line.size() && line[i + 1] == '"') { cur += '"'; i += 2; continue; }
                    ++i;
                    break;
                }
                cur += line[i++];
            }
            if (i < line.size() && line[i] != ',') return why = "text after a quoted field", false;
        } else {
            while (i < line.size() && line[i] != ',') {
                if (line[i] == '"') return why = "quote inside an unquoted field", false;
                cur += line[i++];
            }
        }
        out.push_back(cur);
        if (i >= line.size()) return true;
        ++i;  // the comma
    }
}

// ---- JSON Lines: flat objects of strings, numbers and booleans ----
std::string json_string(const std::string& s) {
    std::string q = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') { q += '\\'; q += static_cast<char>(c); }
        else if (c < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); q += b; }
        else q += static_cast<char>(c);
    }
    return q + "\"";
}

bool json_split(const std::string& line, std::map<std::string, std::string>& out, std::string& why) {
    out.clear();
    JsonCursor c{line};
    if (!c.eat('{')) return why = "expected '{'", false;
    if (c.eat('}')) return true;
    for (;;) {
        std::string key, val;
        if (!json_parse_string(c, key, why)) return false;
        if (!c.eat(':')) return why = "expected ':' after \"" + key + "\"", false;
        c.ws();
        if (c.i < line.size() && line[c.i] == '"') {
            if (!json_parse_string(c, val, why)) return false;
        } else {
            const std::size_t b = c.i;
            while (c.i < line.size() && line[c.i] != ',' && line[c.i] != '}' && line[c.i] != ' ') ++c.i;
            val = line.substr(b, c.i - b);
            if (val == "null") val.clear();
        }
        if (!out.emplace(key, val).second) return why = "key \"" + key + "\" twice", false;
        if (c.eat(',')) continue;
        if (!c.eat('}')) return why = "expected ',' or '}'", false;
        c.ws();
        if (c.i != line.size()) return why = "text after the object", false;
        return true;
    }
}

}  // namespace expt::codec
