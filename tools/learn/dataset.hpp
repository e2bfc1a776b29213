// Datasets as Weka holds them: attributes (numeric or nominal), one row of doubles per instance
// (a nominal value is its index, a missing value is NaN), a class attribute. Readers for ARFF and
// CSV that stop at the first malformed line with "FILE:LINE: message".
#pragma once
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace learn {

struct Attribute {
    std::string name;
    bool nominal = false;
    std::vector<std::string> values;  // nominal: the declared values, in order
    int value_index(std::string_view v) const;  // -1: not declared
};

struct Dataset {
    std::string relation;
    std::vector<Attribute> attributes;
    int class_index = -1;
    std::vector<double> values;  // rows() x attributes.size(), row-major

    std::size_t rows() const { return attributes.empty() ? 0 : values.size() / attributes.size(); }
    int attribute_count() const { return static_cast<int>(attributes.size()); }
    const double* row(std::size_t r) const { return values.data() + r * attributes.size(); }
    double at(std::size_t r, int a) const { return values[r * attributes.size() + static_cast<std::size_t>(a)]; }
    int class_count() const { return static_cast<int>(attributes[static_cast<std::size_t>(class_index)].values.size()); }
    int class_of(std::size_t r) const { return static_cast<int>(at(r, class_index)); }
    bool class_missing(std::size_t r) const { return std::isnan(at(r, class_index)); }
    const Attribute& class_attribute() const { return attributes[static_cast<std::size_t>(class_index)]; }
};

inline bool is_missing(double v) { return std::isnan(v); }

// Parsers of a whole text; `name` is the file name used in error messages. The class attribute
// is left unset (-1); set_class() chooses it.
bool parse_arff(std::string_view text, const std::string& name, Dataset& out, std::string& error);
bool parse_csv(std::string_view text, const std::string& name, Dataset& out, std::string& error);

// Reads FILE (ARFF unless its name ends in .csv) and sets the class attribute from `class_spec`:
// "" or "last" -> last attribute, "first", or a 1-based index as Weka's -c takes it. The class
// must be nominal. Errors: "FILE:LINE: message" (LINE 0 when no line is at fault).
bool read_dataset(const std::string& path, const std::string& class_spec, Dataset& out, std::string& error);
bool set_class(Dataset& d, const std::string& class_spec, const std::string& name, std::string& error);

// Writes d as ARFF, numbers with up to 17 significant digits trimmed (%.17g round-trips), so a
// written file reads back to the same values.
std::string to_arff(const Dataset& d);

}  // namespace learn
