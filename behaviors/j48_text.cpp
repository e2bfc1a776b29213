// The J48 model reader's lexical half: bytes, lines, numbers, and one tree line into its parts.
// Strict: indentation, operators and leaf counts must be exactly as Weka prints them.
#include "behaviors/j48_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace behaviors::j48_text {

bool Errors::fail(int lineno, const char* fmt, ...) {
    char msg[320];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    error_ = std::string(name_) + ":" + std::to_string(lineno) + ": " + msg;
    return false;
}

std::string_view trim_right(std::string_view s) {
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

std::string_view trim(std::string_view s) {
    s = trim_right(s);
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    return s;
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

bool parse_double(std::string_view s, double& out) {
    if (s.empty()) return false;
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (*b == '+') return false;  // Weka never prints a '+'; from_chars would refuse it anyway
    const auto r = std::from_chars(b, e, out);
    return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

bool parse_int(std::string_view s, long& out) {
    if (s.empty()) return false;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool check_bytes(std::string_view text, int& lineno, int& column, unsigned& byte) {
    lineno = 1;
    column = 1;
    for (std::size_t i = 0; i < text.size(); ++i, ++column) {
        const unsigned c = static_cast<unsigned char>(text[i]);
        if (c == '\n') {
            ++lineno;
            column = 0;
            continue;
        }
        const bool crlf = c == '\r' && i + 1 < text.size() && text[i + 1] == '\n';
        if ((c < 0x20 && c != '\t' && !crlf) || c == 0x7F) {
            byte = c;
            return false;
        }
    }
    return true;
}

std::vector<std::string_view> split_lines(std::string_view text) {
    std::vector<std::string_view> raw;
    for (std::size_t b = 0; b <= text.size();) {
        std::size_t e = text.find('\n', b);
        if (e == std::string_view::npos) e = text.size();
        if (b == text.size() && e == b) break;
        raw.push_back(trim_right(text.substr(b, e - b)));
        b = e + 1;
    }
    return raw;
}

namespace {

// "CLASS (N)" or "CLASS (N/E)", with Weka's two-decimal numbers.
bool parse_leaf(std::string_view s, int lineno, TreeLine& out, Errors& errors) {
    const std::size_t open = s.rfind(" (");
    if (open == std::string_view::npos || s.back() != ')' || open == 0)
        return errors.fail(lineno, "leaf '%.*s' is not 'class (n)' or 'class (n/err)'",
                           static_cast<int>(s.size()), s.data());
    out.label = s.substr(0, open);
    std::string_view counts = s.substr(open + 2, s.size() - open - 3);
    const std::size_t slash = counts.find('/');
    std::string_view n_text = counts.substr(0, slash);
    if (!parse_double(n_text, out.weight) || out.weight < 0 || out.weight > kMaxWeight)
        return errors.fail(lineno, "leaf weight '%.*s' is not a number in [0, %g]",
                           static_cast<int>(n_text.size()), n_text.data(), kMaxWeight);
    out.errors = 0;
    if (slash != std::string_view::npos) {
        std::string_view e_text = counts.substr(slash + 1);
        if (!parse_double(e_text, out.errors) || out.errors < 0 || out.errors > kMaxWeight)
            return errors.fail(lineno, "leaf errors '%.*s' is not a number in [0, %g]",
                               static_cast<int>(e_text.size()), e_text.data(), kMaxWeight);
        if (out.errors > out.weight)
            return errors.fail(lineno, "leaf errors %g exceed its weight %g", out.errors, out.weight);
    }
    out.has_leaf = true;
    return true;
}

}  // namespace

bool split_tree_line(std::string_view s, int lineno, TreeLine& out, Errors& errors) {
    out = TreeLine{};
    out.lineno = lineno;
    while (starts_with(s, "|")) {
        if (!starts_with(s, "|   "))
            return errors.fail(lineno, "bad indentation: each level is '|' and three spaces");
        s.remove_prefix(4);
        ++out.depth;
    }
    if (s.empty() || s.front() == ' ' || s.front() == '\t')
        return errors.fail(lineno, "bad indentation: each level is '|' and three spaces");
    if (starts_with(s, ": ")) {
        if (out.depth != 0)
            return errors.fail(lineno, "a leaf without a condition is only allowed as the whole tree");
        out.root_leaf = true;
        return parse_leaf(s.substr(2), lineno, out, errors);
    }
    // The attribute name runs up to the first operator Weka prints: " <= ", " > " or " = ".
    struct { const char* text; Op op; } ops[] = {{" <= ", Op::le}, {" > ", Op::gt}, {" = ", Op::eq}};
    std::size_t at = std::string_view::npos;
    std::size_t op_len = 0;
    for (const auto& o : ops) {
        const std::size_t p = s.find(o.text);
        if (p != std::string_view::npos && p < at) {
            at = p;
            op_len = std::strlen(o.text);
            out.op = o.op;
        }
    }
    if (at == std::string_view::npos || at == 0)
        return errors.fail(lineno,
                           "expected 'attribute <= value', 'attribute > value' or 'attribute = value', got '%.*s'",
                           static_cast<int>(s.size()), s.data());
    out.attr = s.substr(0, at);
    std::string_view rest = s.substr(at + op_len);
    const std::size_t colon = rest.find(": ");
    out.value = rest.substr(0, colon);
    if (out.value.empty()) return errors.fail(lineno, "missing value after the operator");
    if (colon != std::string_view::npos) return parse_leaf(rest.substr(colon + 2), lineno, out, errors);
    if (!rest.empty() && rest.back() == ':') return errors.fail(lineno, "leaf after ':' is missing");
    return true;
}

}  // namespace behaviors::j48_text
