// Tokenizer and Weka/Java number formatting; see text.hpp.
#include "tools/learn/text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace learn {

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const char x = a[i] >= 'A' && a[i] <= 'Z' ? static_cast<char>(a[i] - 'A' + 'a') : a[i];
        const char y = b[i] >= 'A' && b[i] <= 'Z' ? static_cast<char>(b[i] - 'A' + 'a') : b[i];
        if (x != y) return false;
    }
    return true;
}

bool tokenize(std::string_view s, std::vector<Token>& out, std::string& error) {
    out.clear();
    std::size_t i = 0;
    while (i < s.size()) {
        const char c = s[i];
        if (c == ' ' || c == '\t' || c == '\r') {
            ++i;
        } else if (c == '%') {
            break;
        } else if (c == ',' || c == '{' || c == '}') {
            out.push_back(Token{std::string(1, c), false, true});
            ++i;
        } else if (c == '\'' || c == '"') {
            Token t;
            t.quoted = true;
            std::size_t j = i + 1;
            for (; j < s.size() && s[j] != c; ++j) {
                if (s[j] == '\\' && j + 1 < s.size()) {
                    ++j;
                    const char e = s[j];
                    t.text += e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e;
                } else {
                    t.text += s[j];
                }
            }
            if (j >= s.size()) {
                error = std::string("unterminated ") + (c == '\'' ? "'" : "\"") + " quote";
                return false;
            }
            out.push_back(std::move(t));
            i = j + 1;
        } else {
            std::size_t j = i;
            while (j < s.size() && (s[j] == '\0' || !std::strchr(" \t\r,{}%'\"", s[j]))) ++j;
            out.push_back(Token{std::string(s.substr(i, j - i)), false, false});
            i = j;
        }
    }
    return true;
}

bool parse_number(std::string_view s, double& out) {
    if (s.empty() || s.size() > 64) return false;
    char buf[72];
    std::memcpy(buf, s.data(), s.size());
    buf[s.size()] = '\0';
    for (std::size_t i = 0; i < s.size(); ++i)
        if (!std::strchr("0123456789+-.eE", buf[i])) return false;  // no hex, no "nan"/"inf"
    char* end = nullptr;
    out = std::strtod(buf, &end);
    return end == buf + s.size() && std::isfinite(out);
}

std::string quote_if_needed(const std::string& s) {
    bool plain = !s.empty() && s != "?";
    for (char c : s)
        if (static_cast<unsigned char>(c) <= ' ' || std::strchr(",{}%'\"\\", c)) plain = false;
    if (plain) return s;
    std::string q = "'";
    for (char c : s) {
        if (c == '\'' || c == '\\') q += '\\';
        if (c == '\n' || c == '\r' || c == '\t') {
            q += '\\';
            q += c == '\n' ? 'n' : c == '\r' ? 'r' : 't';
            continue;
        }
        q += c;
    }
    return q + "'";
}

std::string shortest(double v) {
    char b[40];
    const auto r = std::to_chars(b, b + sizeof b, v);
    return std::string(b, r.ptr);
}

std::string weka_double(double value, int after) {
    const double temp = value * std::pow(10.0, after);
    if (!(std::fabs(temp) < 9.2233720368547758e18)) return java_double(value);
    const long long p = temp > 0 ? static_cast<long long>(temp + 0.5) : -static_cast<long long>(std::fabs(temp) + 0.5);
    std::string s = std::to_string(p == 0 ? 0 : p);
    if (after == 0) return s;
    long dot = static_cast<long>(s.size()) - after;
    while ((p < 0 && dot < 1) || dot < 0) {
        s.insert(p < 0 ? 1 : 0, 1, '0');
        ++dot;
    }
    s.insert(static_cast<std::size_t>(dot), 1, '.');
    if (p < 0 && s[1] == '.') s.insert(1, 1, '0');
    else if (s[0] == '.') s.insert(0, 1, '0');
    long pos = static_cast<long>(s.size()) - 1;
    while (pos > dot && s[static_cast<std::size_t>(pos)] == '0') s[static_cast<std::size_t>(pos--)] = ' ';
    if (s[static_cast<std::size_t>(pos)] == '.') s[static_cast<std::size_t>(pos)] = ' ';
    const std::size_t a = s.find_first_not_of(' '), z = s.find_last_not_of(' ');
    return s.substr(a, z - a + 1);
}

std::string weka_double(double value, int width, int after) {
    const std::string t = weka_double(value, after);
    if (after >= width || t.find('E') != std::string::npos) return t;
    std::string r(static_cast<std::size_t>(width), ' ');
    long dot;
    if (after > 0) {
        const std::size_t d = t.find('.');
        if (d == std::string::npos) {
            dot = static_cast<long>(t.size());
        } else {
            dot = static_cast<long>(d);
            r[static_cast<std::size_t>(width - after - 1)] = '.';
        }
    } else {
        dot = static_cast<long>(t.size());
    }
    long offset = width - after - dot;
    if (after > 0) --offset;
    if (offset < 0) return t;
    for (long i = 0; i < dot; ++i) r[static_cast<std::size_t>(offset + i)] = t[static_cast<std::size_t>(i)];
    for (long i = dot + 1; i < static_cast<long>(t.size()); ++i)
        r[static_cast<std::size_t>(offset + i)] = t[static_cast<std::size_t>(i)];
    return r;
}

std::string java_double(double v) {
    if (std::isnan(v)) return "NaN";
    if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
    if (v == 0) return std::signbit(v) ? "-0.0" : "0.0";
    char b[48];
    const double a = std::fabs(v);
    if (a >= 1e-3 && a < 1e7) {
        const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::fixed);
        std::string s(b, r.ptr);
        if (s.find('.') == std::string::npos) s += ".0";
        return s;
    }
    const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::scientific);
    std::string s(b, r.ptr);  // d[.ddd]e[+-]XX
    const std::size_t e = s.find('e');
    std::string mant = s.substr(0, e);
    if (mant.find('.') == std::string::npos) mant += ".0";
    return mant + "E" + std::to_string(std::atoi(s.c_str() + e + 1));
}

std::string java_float(float v) {
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::fixed);
    std::string s(b, r.ptr);
    if (s.find('.') == std::string::npos) s += ".0";
    return s;
}

}  // namespace learn
