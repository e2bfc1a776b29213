// The field syntax of trial rows (tools/expt/results): CSV with RFC 4180 quoting and flat JSON
// Lines objects of strings, numbers and booleans; the column table itself is results.cpp's.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace expt::codec {

// One CSV field, quoted when it holds a comma, a quote, a line break or edge spaces.
std::string csv_field(const std::string& s);
// The fields of one CSV line; false with why on bad quoting.
bool csv_split(const std::string& line, std::vector<std::string>& out, std::string& why);
// s as a JSON string literal (quotes, backslashes and control characters escaped).
std::string json_string(const std::string& s);
// The keys and values (numbers and booleans as their text) of one flat JSON object; false with
// why on bad syntax.
bool json_split(const std::string& line, std::map<std::string, std::string>& out, std::string& why);

}  // namespace expt::codec
