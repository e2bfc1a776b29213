// The INI text format of the firmware's config: a strict line reader and the value quoting of
// --print-config. Written for the firmware rather than taken from inih (Debian's libinih is built
// with a 200-byte line buffer and splits longer lines, has no quoting, and reads indented lines
// as continuations), so that every line is read whole and every error names its line.
//
// Grammar, one construct per line (LF or CRLF):
//   blank | ; comment | # comment | [section] | key = value
// key: letters, digits, '_', '-', '.'. value: the rest of the line, spaces trimmed, ended by an
// inline comment (';' or '#' after a space or tab), or a quoted string "..." in which \" \\ and
// \xHH (HH 01..7F, so a value is always UTF-8) are the only escapes and ';' '#' are literal. After a closing quote only
// spaces and a comment may follow.
// Refused with FILE:LINE (and the column where it helps): a line over kMaxIniLine bytes, a NUL
// byte or another control character (tab excepted), bytes that are not UTF-8, a text over
// kMaxIniBytes, an unterminated quote, an unknown escape, anything else that is not the above.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace fw {

constexpr std::size_t kMaxIniLine = 4096;      // bytes per line, without the line end
constexpr std::size_t kMaxIniBytes = 1 << 20;  // bytes per file

// Called for every key = value in file order. Returns false with why set to refuse the value:
// parsing stops and the error is "NAME:LINE: why".
struct IniHandler {
    virtual ~IniHandler() = default;
    virtual bool on_value(const std::string& section, const std::string& key, const std::string& value,
                          std::string& why) = 0;
};

// Parses text; name stands for the file in messages. On error returns false with error =
// "NAME:LINE: message". keys (if not null) gets the number of key = value lines handed on.
bool parse_ini(const char* name, std::string_view text, IniHandler& handler, std::string& error,
               int* keys = nullptr);

// value as the reader reads it back: unchanged when that is safe, else quoted and escaped.
std::string ini_quote(std::string_view value);

}  // namespace fw
