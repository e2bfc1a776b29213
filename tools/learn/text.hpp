// Text helpers of the learner: the ARFF line tokenizer, number parsing, and numbers printed the
// way Weka prints them (Utils.doubleToString, Java's Double.toString).
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace learn {

// One ARFF token: a word, a quoted string (quotes removed, escapes resolved) or one of , { }.
struct Token {
    std::string text;
    bool quoted = false;
    bool punct = false;
    bool is(char c) const { return punct && text.size() == 1 && text[0] == c; }
};

// Splits one line into tokens; '%' outside quotes ends the line. False (with a message) on an
// unterminated quote.
bool tokenize(std::string_view line, std::vector<Token>& out, std::string& error);
bool iequals(std::string_view a, std::string_view b);
// A whole-string finite decimal number (Java's Double.valueOf without NaN/Infinity).
bool parse_number(std::string_view s, double& out);
// s, in single quotes with escapes when it holds a space, quote, comma, brace or '%'.
std::string quote_if_needed(const std::string& s);
// The shortest text that reads back to v ("%.17g" trimmed to the fewest digits).
std::string shortest(double v);

// Weka's Utils.doubleToString(value, afterDecimalPoint): rounded, trailing zeros dropped.
std::string weka_double(double value, int after);
// Weka's Utils.doubleToString(value, width, afterDecimalPoint): decimal-point aligned in width.
std::string weka_double(double value, int width, int after);
// Java's Double.toString (as Weka prints Utils.roundDouble results: "50.0", "3.38", "1.0E7").
std::string java_double(double v);
// Java's Float.toString (Weka prints J48's -C this way: "0.25").
std::string java_float(float v);

}  // namespace learn
