// CSV reader as Weka's CSVLoader reads one: a header row of names, then rows; a column whose
// every known value is a number is numeric, any other is nominal with its values in order of
// first appearance; '?' or an empty field is missing. Also the file/class entry point.
#include <fstream>
#include <sstream>

#include "tools/learn/dataset.hpp"
#include "tools/learn/text.hpp"

namespace learn {

namespace {

// Fields of one CSV line; quotes (' or ") may hold commas. False on an unterminated quote.
bool csv_fields(std::string_view s, std::vector<Token>& out) {
    out.clear();
    std::size_t i = 0;
    while (true) {
        while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
        Token t;
        if (i < s.size() && (s[i] == '"' || s[i] == '\'')) {
            const char q = s[i++];
            t.quoted = true;
            while (i < s.size() && s[i] != q) t.text += s[i++];
            if (i >= s.size()) return false;
            ++i;
            while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
        } else {
            const std::size_t j = s.find(',', i);
            std::string_view f = s.substr(i, j == std::string_view::npos ? std::string_view::npos : j - i);
            while (!f.empty() && (f.back() == ' ' || f.back() == '\t')) f.remove_suffix(1);
            t.text = std::string(f);
            i = j == std::string_view::npos ? s.size() : j;
        }
        out.push_back(std::move(t));
        if (i >= s.size()) return true;
        if (s[i] != ',') return false;
        ++i;
    }
}

}  // namespace

bool parse_csv(std::string_view text, const std::string& name, Dataset& out, std::string& error) {
    out = Dataset{};
    auto fail = [&](int line, const std::string& msg) {
        error = name + ":" + std::to_string(line) + ": " + msg;
        out = Dataset{};
        return false;
    };
    std::vector<std::vector<Token>> rows;
    std::vector<int> linenos;
    int line = 0;
    std::vector<Token> f;
    for (std::size_t b = 0; b < text.size();) {
        std::size_t e = text.find('\n', b);
        if (e == std::string_view::npos) e = text.size();
        std::string_view s = text.substr(b, e - b);
        b = e + 1;
        ++line;
        if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
        if (s.find_first_not_of(" \t") == std::string_view::npos) continue;
        if (!csv_fields(s, f)) return fail(line, "unterminated quote or text after a quoted field");
        if (!rows.empty() && f.size() != rows[0].size())
            return fail(line, std::to_string(f.size()) + " fields where the header has " + std::to_string(rows[0].size()));
        rows.push_back(f);
        linenos.push_back(line);
    }
    if (rows.empty()) return fail(0, "empty file: a header row of attribute names is expected");
    const std::size_t na = rows[0].size();
    for (std::size_t a = 0; a < na; ++a) {
        Attribute at;
        at.name = rows[0][a].text;
        if (at.name.empty()) return fail(linenos[0], "column " + std::to_string(a + 1) + " has no name");
        for (const Attribute& o : out.attributes)
            if (o.name == at.name) return fail(linenos[0], "column name '" + at.name + "' appears twice");
        double v;
        for (std::size_t r = 1; r < rows.size() && !at.nominal; ++r) {
            const Token& t = rows[r][a];
            if (t.text.empty() || (t.text == "?" && !t.quoted)) continue;
            at.nominal = t.quoted || !parse_number(t.text, v);
        }
        out.attributes.push_back(std::move(at));
    }
    for (std::size_t r = 1; r < rows.size(); ++r) {
        for (std::size_t a = 0; a < na; ++a) {
            const Token& t = rows[r][a];
            Attribute& at = out.attributes[a];
            double v = NAN;
            if (t.text.empty() || (t.text == "?" && !t.quoted)) {
                v = NAN;
            } else if (at.nominal) {
                int idx = at.value_index(t.text);
                if (idx < 0) {
                    idx = static_cast<int>(at.values.size());
                    at.values.push_back(t.text);
                }
                v = idx;
            } else {
                parse_number(t.text, v);
            }
            out.values.push_back(v);
        }
    }
    for (Attribute& at : out.attributes)
        if (at.nominal && at.values.empty()) at.nominal = false;  // all missing: numeric, as Weka
    out.relation = name;
    return true;
}

bool set_class(Dataset& d, const std::string& spec, const std::string& name, std::string& error) {
    const int n = d.attribute_count();
    int c = n - 1;
    if (spec == "first") {
        c = 0;
    } else if (!spec.empty() && spec != "last") {
        double v = 0;
        if (!parse_number(spec, v) || v != static_cast<int>(v) || v < 1 || v > n) {
            error = name + ":0: class index '" + spec + "' is not 'first', 'last' or 1.." + std::to_string(n);
            return false;
        }
        c = static_cast<int>(v) - 1;
    }
    if (n < 2) {
        error = name + ":0: at least two attributes are needed (inputs and a class)";
        return false;
    }
    if (!d.attributes[static_cast<std::size_t>(c)].nominal) {
        error = name + ":0: the class attribute '" + d.attributes[static_cast<std::size_t>(c)].name +
                "' is numeric; these learners need a nominal class (choose another with -c)";
        return false;
    }
    d.class_index = c;
    return true;
}

bool read_dataset(const std::string& path, const std::string& class_spec, Dataset& out, std::string& error) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = path + ":0: cannot open the file";
        return false;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    const bool csv = path.size() >= 4 && iequals(std::string_view(path).substr(path.size() - 4), ".csv");
    const bool ok = csv ? parse_csv(ss.str(), path, out, error) : parse_arff(ss.str(), path, out, error);
    return ok && set_class(out, class_spec, path, error);
}

}  // namespace learn
