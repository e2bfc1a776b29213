// The lexical half of the J48 model reader (behaviors/j48_parser.cpp is the other): the bytes a
// model file may hold, its lines, and one printed tree line split into depth, condition and leaf.
// Internal to behaviors/ (j48.hpp is the interface); nothing here allocates but std::string errors.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace behaviors::j48_text {

// Leaf weights are stored as float: anything larger is no training set (and would not convert).
constexpr double kMaxWeight = 1e12;
constexpr std::size_t kMaxModelBytes = 1 << 20;

// Where the reader's errors go: "NAME:LINE: message" into error.
class Errors {
public:
    Errors(const char* name, std::string& error) : name_(name), error_(error) {}
    // Always returns false, so a check reads `return errors.fail(line, "...", ...)`.
    bool fail(int lineno, const char* fmt, ...) __attribute__((format(printf, 3, 4)));

private:
    const char* name_;
    std::string& error_;
};

enum class Op : std::uint8_t { none, le, gt, eq };

// One line of the printed tree, split into its parts (views into the source text).
struct TreeLine {
    int lineno = 0;
    int depth = 0;
    bool root_leaf = false;  // ": class (n)" at depth 0: the whole tree is one leaf
    std::string_view attr, value;
    Op op = Op::none;
    bool has_leaf = false;
    std::string_view label;
    double weight = 0, errors = 0;
};

std::string_view trim_right(std::string_view s);
std::string_view trim(std::string_view s);
bool starts_with(std::string_view s, std::string_view p);
// A finite number as Weka prints it (no '+'), the whole of s.
bool parse_double(std::string_view s, double& out);
// A whole number, the whole of s.
bool parse_int(std::string_view s, long& out);

// Bytes a model file may not hold: NUL and control characters but tab and the CR of a CRLF.
// False at the first one, with its line, column and value.
bool check_bytes(std::string_view text, int& lineno, int& column, unsigned& byte);

// The lines of text, each without its trailing CR, blanks and tabs (line N is element N-1).
std::vector<std::string_view> split_lines(std::string_view text);

// Splits one tree line ("|   " per level, then "attr OP value", then ": class (n/err)" if a
// leaf; or ": class (n)" alone for a one-leaf tree) into out.
bool split_tree_line(std::string_view s, int lineno, TreeLine& out, Errors& errors);

}  // namespace behaviors::j48_text
