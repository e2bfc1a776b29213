// Reader of Weka's printed J48 tree and J48-style routing. The reader is strict: indentation,
// branch pairs and the leaf/size trailer must be exactly as Weka prints them, so a damaged model
// file is refused at start-up with the line that is wrong instead of classifying wrongly.
#include "behaviors/j48.hpp"

#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <vector>

#include "util/read_file.hpp"

namespace behaviors {

int NumericSchema::attribute_index(std::string_view name) const {
    for (int i = 0; i < count_; ++i)
        if (name == names_[i]) return i;
    return -1;
}

namespace {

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

// Leaf weights are stored as float: anything larger is no training set (and would not convert).
constexpr double kMaxWeight = 1e12;
constexpr std::size_t kMaxModelBytes = 1 << 20;

// Bytes a model file may not hold: NUL and control characters but tab and the CR of a CRLF.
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

bool parse_int(std::string_view s, long& out) {
    if (s.empty()) return false;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

// Holds the state of one parse; a friend of J48Tree so the tree keeps a plain interface.
class J48Parser {
public:
    J48Parser(J48Tree& tree, const char* name, const AttributeSchema& schema, std::string& error)
        : tree_(tree), name_(name), schema_(schema), error_(error) {}

    bool run(std::string_view text);

private:
    bool fail(int lineno, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
    bool split_line(std::string_view s, int lineno, TreeLine& out);
    bool parse_leaf(std::string_view s, int lineno, TreeLine& out);
    int new_node(int lineno);
    int add_class(std::string_view label, int lineno);
    // Parses the branches printed at `depth` starting at lines_[pos_] into children of parent.
    bool parse_split(int depth, int parent);
    bool parse_trailer(const std::vector<std::string_view>& raw, std::size_t i);

    J48Tree& tree_;
    const char* name_;
    const AttributeSchema& schema_;
    std::string& error_;
    std::vector<TreeLine> lines_;
    std::size_t pos_ = 0;
    int last_lineno_ = 0;
};

bool J48Parser::fail(int lineno, const char* fmt, ...) {
    char msg[320];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    error_ = std::string(name_) + ":" + std::to_string(lineno) + ": " + msg;
    return false;
}

int J48Parser::new_node(int lineno) {
    if (tree_.count_ >= J48Tree::kMaxNodes) {
        fail(lineno, "tree needs more than %d nodes (J48Tree::kMaxNodes)", J48Tree::kMaxNodes);
        return -1;
    }
    const int i = tree_.count_++;
    tree_.nodes_[i] = J48Node{};
    tree_.nodes_[i].line = lineno;
    return i;
}

int J48Parser::add_class(std::string_view label, int lineno) {
    const int known = tree_.class_index(label);
    if (known >= 0) return known;
    if (label.size() > static_cast<std::size_t>(J48Tree::kMaxLabelChars)) {
        fail(lineno, "class label '%.*s' longer than %d characters", static_cast<int>(label.size()),
             label.data(), J48Tree::kMaxLabelChars);
        return -1;
    }
    if (tree_.classes_ >= J48Tree::kMaxClasses) {
        fail(lineno, "more than %d classes (J48Tree::kMaxClasses)", J48Tree::kMaxClasses);
        return -1;
    }
    const int c = tree_.classes_++;
    std::memcpy(tree_.labels_[c], label.data(), label.size());
    tree_.labels_[c][label.size()] = '\0';
    return c;
}

// "CLASS (N)" or "CLASS (N/E)", with Weka's two-decimal numbers.
bool J48Parser::parse_leaf(std::string_view s, int lineno, TreeLine& out) {
    const std::size_t open = s.rfind(" (");
    if (open == std::string_view::npos || s.back() != ')' || open == 0)
        return fail(lineno, "leaf '%.*s' is not 'class (n)' or 'class (n/err)'",
                    static_cast<int>(s.size()), s.data());
    out.label = s.substr(0, open);
    std::string_view counts = s.substr(open + 2, s.size() - open - 3);
    const std::size_t slash = counts.find('/');
    std::string_view n_text = counts.substr(0, slash);
    if (!parse_double(n_text, out.weight) || out.weight < 0 || out.weight > kMaxWeight)
        return fail(lineno, "leaf weight '%.*s' is not a number in [0, %g]", static_cast<int>(n_text.size()),
                    n_text.data(), kMaxWeight);
    out.errors = 0;
    if (slash != std::string_view::npos) {
        std::string_view e_text = counts.substr(slash + 1);
        if (!parse_double(e_text, out.errors) || out.errors < 0 || out.errors > kMaxWeight)
            return fail(lineno, "leaf errors '%.*s' is not a number in [0, %g]",
                        static_cast<int>(e_text.size()), e_text.data(), kMaxWeight);
        if (out.errors > out.weight)
            return fail(lineno, "leaf errors %g exceed its weight %g", out.errors, out.weight);
    }
    out.has_leaf = true;
    return true;
}

bool J48Parser::split_line(std::string_view s, int lineno, TreeLine& out) {
    out = TreeLine{};
    out.lineno = lineno;
    while (starts_with(s, "|")) {
        if (!starts_with(s, "|   "))
            return fail(lineno, "bad indentation: each level is '|' and three spaces");
        s.remove_prefix(4);
        ++out.depth;
    }
    if (s.empty() || s.front() == ' ' || s.front() == '\t')
        return fail(lineno, "bad indentation: each level is '|' and three spaces");
    if (starts_with(s, ": ")) {
        if (out.depth != 0) return fail(lineno, "a leaf without a condition is only allowed as the whole tree");
        out.root_leaf = true;
        return parse_leaf(s.substr(2), lineno, out);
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
        return fail(lineno, "expected 'attribute <= value', 'attribute > value' or 'attribute = value', got '%.*s'",
                    static_cast<int>(s.size()), s.data());
    out.attr = s.substr(0, at);
    std::string_view rest = s.substr(at + op_len);
    const std::size_t colon = rest.find(": ");
    out.value = rest.substr(0, colon);
    if (out.value.empty()) return fail(lineno, "missing value after the operator");
    if (colon != std::string_view::npos) return parse_leaf(rest.substr(colon + 2), lineno, out);
    if (!rest.empty() && rest.back() == ':') return fail(lineno, "leaf after ':' is missing");
    return true;
}

bool J48Parser::parse_split(int depth, int parent) {
    if (pos_ >= lines_.size())
        return fail(last_lineno_ + 1, "tree ends where a branch at depth %d was expected", depth);
    const TreeLine& first = lines_[pos_];
    if (first.depth != depth)
        return fail(first.lineno, "indentation depth %d where depth %d was expected", first.depth, depth);
    if (first.root_leaf) return fail(first.lineno, "a leaf without a condition is only allowed as the whole tree");
    const int attr = schema_.attribute_index(first.attr);
    if (attr < 0 || attr >= schema_.attribute_count())
        return fail(first.lineno, "unknown attribute '%.*s'", static_cast<int>(first.attr.size()),
                    first.attr.data());
    if (attr > INT16_MAX)
        return fail(first.lineno, "attribute '%.*s' has index %d, over %d", static_cast<int>(first.attr.size()),
                    first.attr.data(), attr, INT16_MAX);
    const bool nominal = schema_.is_nominal(attr);
    J48Node& p = tree_.nodes_[parent];
    p.attr = static_cast<std::int16_t>(attr);
    p.kind = nominal ? J48NodeKind::nominal : J48NodeKind::numeric;
    const std::string_view threshold_text = first.value;
    if (!nominal) {
        if (first.op != Op::le)
            return fail(first.lineno, "numeric attribute '%.*s': the first branch must be '<='",
                        static_cast<int>(first.attr.size()), first.attr.data());
        if (!parse_double(threshold_text, p.threshold))
            return fail(first.lineno, "threshold '%.*s' is not a number",
                        static_cast<int>(threshold_text.size()), threshold_text.data());
    } else if (first.op != Op::eq) {
        return fail(first.lineno, "nominal attribute '%.*s' needs '=' branches",
                    static_cast<int>(first.attr.size()), first.attr.data());
    }

    int branch = 0;
    int prev_child = -1;
    while (true) {
        if (pos_ >= lines_.size() || lines_[pos_].depth < depth) break;
        const TreeLine& ln = lines_[pos_];
        if (ln.depth > depth)
            return fail(ln.lineno, "indentation depth %d where depth %d was expected", ln.depth, depth);
        if (!nominal && branch == 2)
            return fail(ln.lineno, "a numeric split has two branches; a third line at depth %d", depth);
        if (ln.attr != first.attr)
            return fail(ln.lineno, "branch on '%.*s' where the split on '%.*s' (line %d) continues",
                        static_cast<int>(ln.attr.size()), ln.attr.data(),
                        static_cast<int>(first.attr.size()), first.attr.data(), first.lineno);
        std::int16_t edge_value = -1;
        if (!nominal) {
            const Op want = branch == 0 ? Op::le : Op::gt;
            if (ln.op != want || ln.value != threshold_text)
                return fail(ln.lineno, "expected '%.*s %s %.*s' (the split at line %d)",
                            static_cast<int>(first.attr.size()), first.attr.data(),
                            branch == 0 ? "<=" : ">", static_cast<int>(threshold_text.size()),
                            threshold_text.data(), first.lineno);
        } else {
            if (ln.op != Op::eq)
                return fail(ln.lineno, "nominal attribute '%.*s' needs '=' branches",
                            static_cast<int>(ln.attr.size()), ln.attr.data());
            const int v = schema_.value_index(attr, ln.value);
            if (v < 0)
                return fail(ln.lineno, "attribute '%.*s' has no value '%.*s'", static_cast<int>(ln.attr.size()),
                            ln.attr.data(), static_cast<int>(ln.value.size()), ln.value.data());
            if (v > INT16_MAX)
                return fail(ln.lineno, "value '%.*s' has index %d, over %d", static_cast<int>(ln.value.size()),
                            ln.value.data(), v, INT16_MAX);
            for (int s = tree_.nodes_[parent].first_child; s >= 0; s = tree_.nodes_[s].next_sibling)
                if (tree_.nodes_[s].edge_value == v)
                    return fail(ln.lineno, "'%.*s = %.*s' given twice (first at line %d)",
                                static_cast<int>(ln.attr.size()), ln.attr.data(), static_cast<int>(ln.value.size()),
                                ln.value.data(), tree_.nodes_[s].line);
            edge_value = static_cast<std::int16_t>(v);
        }
        const int child = new_node(ln.lineno);
        if (child < 0) return false;
        J48Node& c = tree_.nodes_[child];
        c.parent = static_cast<std::int16_t>(parent);
        c.edge_value = edge_value;
        c.edge_branch = nominal ? -1 : static_cast<std::int8_t>(branch);
        if (prev_child < 0)
            tree_.nodes_[parent].first_child = static_cast<std::int16_t>(child);
        else
            tree_.nodes_[prev_child].next_sibling = static_cast<std::int16_t>(child);
        prev_child = child;
        ++pos_;
        if (ln.has_leaf) {
            const int cls = add_class(ln.label, ln.lineno);
            if (cls < 0) return false;
            c.kind = J48NodeKind::leaf;
            c.cls = static_cast<std::int16_t>(cls);
            c.weight = static_cast<float>(ln.weight);
            c.errors = static_cast<float>(ln.errors);
            ++tree_.leaves_;
        } else {
            if (pos_ >= lines_.size() || lines_[pos_].depth <= depth)
                return fail(pos_ < lines_.size() ? lines_[pos_].lineno : ln.lineno + 1,
                            "the branch at line %d has neither a leaf nor a subtree at depth %d",
                            ln.lineno, depth + 1);
            if (!parse_split(depth + 1, child)) return false;
        }
        ++branch;
    }
    if (!nominal && branch != 2)
        return fail(pos_ < lines_.size() ? lines_[pos_].lineno : last_lineno_ + 1,
                    "expected '%.*s > %.*s' to close the split at line %d",
                    static_cast<int>(first.attr.size()), first.attr.data(),
                    static_cast<int>(threshold_text.size()), threshold_text.data(), first.lineno);
    return true;
}

bool J48Parser::parse_trailer(const std::vector<std::string_view>& raw, std::size_t i) {
    // "Number of Leaves  : \t5" then "Size of the tree : \t9", blank lines between.
    struct Want { const char* prefix; int value; const char* what; } wants[] = {
        {"Number of Leaves", tree_.leaves_, "leaves"}, {"Size of the tree", tree_.count_, "nodes"}};
    for (const Want& w : wants) {
        while (i < raw.size() && trim(raw[i]).empty()) ++i;
        if (i >= raw.size())
            return fail(static_cast<int>(raw.size()), "file ends before '%s : N'", w.prefix);
        const int lineno = static_cast<int>(i) + 1;
        std::string_view s = trim(raw[i]);
        if (!starts_with(s, w.prefix))
            return fail(lineno, "expected '%s : N', got '%.*s'", w.prefix, static_cast<int>(s.size()), s.data());
        s = trim(s.substr(std::strlen(w.prefix)));
        long n = -1;
        if (s.empty() || s.front() != ':' || !parse_int(trim(s.substr(1)), n))
            return fail(lineno, "expected '%s : N' with a whole number N", w.prefix);
        if (n != w.value)
            return fail(lineno, "'%s' says %ld but the tree has %d %s", w.prefix, n, w.value, w.what);
        ++i;
    }
    return true;
}

bool J48Parser::run(std::string_view text) {
    std::vector<std::string_view> raw;
    for (std::size_t b = 0; b <= text.size();) {
        std::size_t e = text.find('\n', b);
        if (e == std::string_view::npos) e = text.size();
        if (b == text.size() && e == b) break;
        raw.push_back(trim_right(text.substr(b, e - b)));
        b = e + 1;
    }
    last_lineno_ = static_cast<int>(raw.size());
    int bad_line = 0, bad_col = 0;
    unsigned bad_byte = 0;
    if (!check_bytes(text, bad_line, bad_col, bad_byte))
        return fail(bad_line, "%s 0x%02X at column %d", bad_byte == 0 ? "NUL byte" : "control character", bad_byte,
                    bad_col);

    std::size_t i = 0;
    while (i < raw.size() && trim(raw[i]) != "J48 pruned tree" && trim(raw[i]) != "J48 unpruned tree") ++i;
    if (i == raw.size())
        return fail(raw.empty() ? 1 : last_lineno_, "no 'J48 pruned tree' (or 'J48 unpruned tree') header");
    ++i;
    if (i >= raw.size() || trim(raw[i]).empty() || trim(raw[i]).find_first_not_of('-') != std::string_view::npos)
        return fail(static_cast<int>(i) + 1, "expected a line of dashes under the header");
    ++i;
    if (i >= raw.size() || !trim(raw[i]).empty())
        return fail(static_cast<int>(i) + 1, "expected an empty line between the dashes and the tree");
    ++i;
    if (i >= raw.size() || raw[i].empty()) return fail(static_cast<int>(i) + 1, "the tree is empty");

    for (; i < raw.size() && !raw[i].empty(); ++i) {
        TreeLine ln;
        if (lines_.size() + 1 >= static_cast<std::size_t>(J48Tree::kMaxNodes))  // the root is one more
            return fail(static_cast<int>(i) + 1, "tree needs more than %d nodes (J48Tree::kMaxNodes)",
                        J48Tree::kMaxNodes);
        if (!split_line(raw[i], static_cast<int>(i) + 1, ln)) return false;
        lines_.push_back(ln);
    }
    last_lineno_ = static_cast<int>(i);

    const int root = new_node(lines_[0].lineno);
    if (root < 0) return false;
    if (lines_[0].root_leaf) {
        const TreeLine& ln = lines_[0];
        const int cls = add_class(ln.label, ln.lineno);
        if (cls < 0) return false;
        tree_.nodes_[root].cls = static_cast<std::int16_t>(cls);
        tree_.nodes_[root].weight = static_cast<float>(ln.weight);
        tree_.nodes_[root].errors = static_cast<float>(ln.errors);
        tree_.leaves_ = 1;
        pos_ = 1;
    } else if (!parse_split(0, root)) {
        return false;
    }
    if (pos_ < lines_.size())
        return fail(lines_[pos_].lineno, "line after the end of the tree (indentation depth %d)",
                    lines_[pos_].depth);
    return parse_trailer(raw, i);
}

void J48Tree::clear() {
    count_ = leaves_ = classes_ = 0;
    attributes_ = 0;
}

bool J48Tree::parse(std::string_view text, const char* name, const AttributeSchema& schema,
                    std::string& error) {
    clear();
    J48Parser p(*this, name, schema, error);
    if (!p.run(text)) {
        clear();
        return false;
    }
    attributes_ = schema.attribute_count();
    return true;
}

bool J48Tree::load(const char* path, const AttributeSchema& schema, std::string& error) {
    std::string text;
    if (!util::read_regular_file(path, kMaxModelBytes, text, error)) {
        clear();
        error = "model " + error;
        return false;
    }
    return parse(text, path, schema, error);
}

int J48Tree::class_index(std::string_view label) const {
    for (int c = 0; c < classes_; ++c)
        if (label == labels_[c]) return c;
    return -1;
}

int J48Tree::leaf_of(const double* x) const {
    if (count_ == 0) return -1;
    int i = 0;
    while (nodes_[i].kind != J48NodeKind::leaf) {
        const J48Node& n = nodes_[i];
        const double v = x[n.attr];
        if (std::isnan(v)) return -1;
        int c = n.first_child;
        if (n.kind == J48NodeKind::numeric) {
            // J48's Utils.smOrEq(v, threshold): within SMALL above the threshold still goes left.
            const bool left = v <= n.threshold || v - n.threshold < kSmall;
            if (!left) c = nodes_[c].next_sibling;
        } else {
            // A nominal value is a value index: anything but a whole number in the range an edge
            // can hold is no branch's (and must not reach the int conversion).
            if (!(v >= 0 && v <= INT16_MAX) || v != std::floor(v)) return -1;
            const int vi = static_cast<int>(v);
            while (c >= 0 && nodes_[c].edge_value != vi) c = nodes_[c].next_sibling;
            if (c < 0) return -1;
        }
        i = c;
    }
    return i;
}

int J48Tree::classify(const double* x) const {
    const int leaf = leaf_of(x);
    return leaf < 0 ? -1 : nodes_[leaf].cls;
}

bool J48Tree::reachable(int i) const {
    // Walk to the root collecting, per edge, the interval [lo, hi) the edge admits; any numeric
    // attribute whose intervals do not overlap makes the node unreachable.
    for (int a = i; nodes_[a].parent >= 0; a = nodes_[a].parent) {
        const J48Node& pa = nodes_[nodes_[a].parent];
        if (pa.kind != J48NodeKind::numeric) continue;
        double lo = -INFINITY, hi = INFINITY;
        for (int b = i; nodes_[b].parent >= 0; b = nodes_[b].parent) {
            const J48Node& pb = nodes_[nodes_[b].parent];
            if (pb.kind != J48NodeKind::numeric || pb.attr != pa.attr) continue;
            const double cut = pb.threshold + kSmall;
            if (nodes_[b].edge_branch == 0)
                hi = std::fmin(hi, cut);
            else
                lo = std::fmax(lo, cut);
        }
        if (lo >= hi) return false;
    }
    return true;
}

}  // namespace behaviors
