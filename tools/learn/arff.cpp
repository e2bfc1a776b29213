// ARFF reader and writer, as Weka 3.6 reads ARFF: '%' comments, case-insensitive keywords,
// quoted names and values, numeric/real/integer and nominal attributes, '?' for missing. Sparse
// rows, string, date and relational attributes are refused with the line that has them.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "tools/learn/dataset.hpp"
#include "tools/learn/text.hpp"

namespace learn {

int Attribute::value_index(std::string_view v) const {
    for (std::size_t i = 0; i < values.size(); ++i)
        if (values[i] == v) return static_cast<int>(i);
    return -1;
}

namespace {

class ArffParser {
public:
    ArffParser(const std::string& name, Dataset& out, std::string& error) : name_(name), out_(out), error_(error) {}
    bool run(std::string_view text);

private:
    bool fail(int line, const std::string& msg) {
        error_ = name_ + ":" + std::to_string(line) + ": " + msg;
        return false;
    }
    bool header_line(const std::vector<Token>& t, int line);
    bool attribute(const std::vector<Token>& t, int line);
    bool data_line(const std::vector<Token>& t, int line);

    const std::string& name_;
    Dataset& out_;
    std::string& error_;
    bool seen_relation_ = false, in_data_ = false;
};

bool keyword(const Token& t, const char* k) { return !t.quoted && iequals(t.text, k); }

bool ArffParser::attribute(const std::vector<Token>& t, int line) {
    if (t.size() < 3) return fail(line, "@attribute needs a name and a type");
    Attribute a;
    a.name = t[1].text;
    if (a.name.empty()) return fail(line, "@attribute with an empty name");
    for (const Attribute& b : out_.attributes)
        if (b.name == a.name) return fail(line, "attribute '" + a.name + "' declared twice");
    if (t[2].is('{')) {
        a.nominal = true;
        std::size_t i = 3;
        while (i < t.size() && !t[i].is('}')) {
            if (t[i].is(',') || t[i].is('{')) return fail(line, "nominal value expected in '{...}'");
            if (a.value_index(t[i].text) >= 0) return fail(line, "nominal value '" + t[i].text + "' declared twice");
            a.values.push_back(t[i].text);
            ++i;
            if (i < t.size() && t[i].is(',')) ++i;
            else if (i < t.size() && !t[i].is('}')) return fail(line, "',' or '}' expected after '" + a.values.back() + "'");
        }
        if (i >= t.size()) return fail(line, "'}' missing at the end of the nominal values");
        if (i + 1 != t.size()) return fail(line, "text after '}'");
        if (a.values.empty()) return fail(line, "nominal attribute '" + a.name + "' has no values");
    } else if (keyword(t[2], "numeric") || keyword(t[2], "real") || keyword(t[2], "integer")) {
        if (t.size() != 3) return fail(line, "text after the type of '" + a.name + "'");
    } else if (keyword(t[2], "string") || keyword(t[2], "date") || keyword(t[2], "relational")) {
        return fail(line, "attribute '" + a.name + "': type " + t[2].text + " is not supported (numeric and nominal are)");
    } else {
        return fail(line, "attribute '" + a.name + "': unknown type '" + t[2].text + "'");
    }
    out_.attributes.push_back(std::move(a));
    return true;
}

bool ArffParser::header_line(const std::vector<Token>& t, int line) {
    if (keyword(t[0], "@relation")) {
        if (seen_relation_) return fail(line, "second @relation");
        if (t.size() != 2) return fail(line, "@relation needs one name");
        out_.relation = t[1].text;
        seen_relation_ = true;
        return true;
    }
    if (!seen_relation_) return fail(line, "@relation expected first");
    if (keyword(t[0], "@attribute")) return attribute(t, line);
    if (keyword(t[0], "@data")) {
        if (t.size() != 1) return fail(line, "text after @data");
        if (out_.attributes.empty()) return fail(line, "@data before any @attribute");
        in_data_ = true;
        return true;
    }
    return fail(line, "'@relation', '@attribute' or '@data' expected, got '" + t[0].text + "'");
}

bool ArffParser::data_line(const std::vector<Token>& t, int line) {
    if (t[0].is('{')) return fail(line, "sparse rows ('{index value, ...}') are not supported");
    const std::size_t na = out_.attributes.size();
    std::size_t k = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (i % 2 == 1) {
            if (!t[i].is(',')) return fail(line, "',' expected after value " + std::to_string(k));
            if (i + 1 == t.size()) return fail(line, "value missing after the last ','");
            continue;
        }
        if (t[i].is(',') || t[i].is('{') || t[i].is('}')) return fail(line, "value expected, got '" + t[i].text + "'");
        if (k >= na) return fail(line, "more than " + std::to_string(na) + " values");
        const Attribute& a = out_.attributes[k];
        double v = 0;
        if (!t[i].quoted && t[i].text == "?") {
            v = NAN;
        } else if (a.nominal) {
            const int idx = a.value_index(t[i].text);
            if (idx < 0) return fail(line, "'" + t[i].text + "' is not a declared value of '" + a.name + "'");
            v = idx;
        } else if (!parse_number(t[i].text, v)) {
            return fail(line, "attribute '" + a.name + "': number expected, got '" + t[i].text + "'");
        }
        out_.values.push_back(v);
        ++k;
    }
    if (k != na) return fail(line, std::to_string(k) + " values where " + std::to_string(na) + " attributes are declared");
    return true;
}

bool ArffParser::run(std::string_view text) {
    out_ = Dataset{};
    int line = 0;
    std::vector<Token> t;
    for (std::size_t b = 0; b < text.size();) {
        std::size_t e = text.find('\n', b);
        if (e == std::string_view::npos) e = text.size();
        ++line;
        std::string terr;
        if (!tokenize(text.substr(b, e - b), t, terr)) return fail(line, terr);
        b = e + 1;
        if (t.empty()) continue;
        if (!(in_data_ ? data_line(t, line) : header_line(t, line))) return false;
    }
    if (!in_data_) return fail(line, "file ends before @data");
    return true;
}

}  // namespace

bool parse_arff(std::string_view text, const std::string& name, Dataset& out, std::string& error) {
    ArffParser p(name, out, error);
    if (p.run(text)) return true;
    out = Dataset{};
    return false;
}

std::string to_arff(const Dataset& d) {
    std::string s = "@relation " + quote_if_needed(d.relation) + "\n\n";
    for (const Attribute& a : d.attributes) {
        s += "@attribute " + quote_if_needed(a.name) + " ";
        if (!a.nominal) {
            s += "numeric\n";
            continue;
        }
        s += "{";
        for (std::size_t i = 0; i < a.values.size(); ++i) s += (i ? "," : "") + quote_if_needed(a.values[i]);
        s += "}\n";
    }
    s += "\n@data\n";
    for (std::size_t r = 0; r < d.rows(); ++r) {
        for (int a = 0; a < d.attribute_count(); ++a) {
            if (a) s += ',';
            const double v = d.at(r, a);
            const Attribute& at = d.attributes[static_cast<std::size_t>(a)];
            if (is_missing(v)) s += '?';
            else if (at.nominal) s += quote_if_needed(at.values[static_cast<std::size_t>(v)]);
            else s += shortest(v);
        }
        s += '\n';
    }
    return s;
}

}  // namespace learn
