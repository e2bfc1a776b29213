// The J48 model reader's structural half: Weka's header, the tree's branches into J48Tree's node
// pool, the leaf/size trailer (behaviors/j48_text.cpp splits the lines). Strict: branch pairs and
// the trailer must be exactly as Weka prints them, so a damaged model file is refused at start-up
// with the line that is wrong instead of classifying wrongly.
#include <cstring>
#include <vector>

#include "behaviors/j48.hpp"
#include "behaviors/j48_text.hpp"
#include "util/read_file.hpp"

namespace behaviors {

using j48_text::Op;
using j48_text::TreeLine;

// Holds the state of one parse; a friend of J48Tree so the tree keeps a plain interface.
class J48Parser {
public:
    J48Parser(J48Tree& tree, const char* name, const AttributeSchema& schema, std::string& error)
        : tree_(tree), schema_(schema), err_(name, error) {}

    bool run(std::string_view text);

private:
    // The split a run of branch lines at one depth belongs to (its first line names it).
    struct Split {
        const TreeLine* first = nullptr;
        int depth = 0;
        int parent = -1;
        int attr = -1;
        bool nominal = false;
    };

    bool read_header(const std::vector<std::string_view>& raw, std::size_t& i);
    int new_node(int lineno);
    int add_class(std::string_view label, int lineno);
    // Parses the branches printed at `depth` starting at lines_[pos_] into children of parent.
    bool parse_split(int depth, int parent);
    // The split's first line: its attribute, kind and (numeric) threshold into the parent node.
    bool open_split(Split& s);
    // One branch line's condition against its split; a nominal value's index into edge_value.
    bool check_branch(const Split& s, const TreeLine& ln, int branch, std::int16_t& edge_value);
    // The branch's node, linked after prev_child; its leaf, or the subtree under it.
    bool add_branch(const Split& s, const TreeLine& ln, int branch, std::int16_t edge_value, int& prev_child);
    bool parse_trailer(const std::vector<std::string_view>& raw, std::size_t i);

    J48Tree& tree_;
    const AttributeSchema& schema_;
    j48_text::Errors err_;
    std::vector<TreeLine> lines_;
    std::size_t pos_ = 0;
    int last_lineno_ = 0;
};

int J48Parser::new_node(int lineno) {
    if (tree_.count_ >= J48Tree::kMaxNodes) {
        err_.fail(lineno, "tree needs more than %d nodes (J48Tree::kMaxNodes)", J48Tree::kMaxNodes);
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
        err_.fail(lineno, "class label '%.*s' longer than %d characters", static_cast<int>(label.size()),
                  label.data(), J48Tree::kMaxLabelChars);
        return -1;
    }
    if (tree_.classes_ >= J48Tree::kMaxClasses) {
        err_.fail(lineno, "more than %d classes (J48Tree::kMaxClasses)", J48Tree::kMaxClasses);
        return -1;
    }
    const int c = tree_.classes_++;
    std::memcpy(tree_.labels_[c], label.data(), label.size());
    tree_.labels_[c][label.size()] = '\0';
    return c;
}

bool J48Parser::open_split(Split& s) {
    const TreeLine& first = *s.first;
    if (first.depth != s.depth)
        return err_.fail(first.lineno, "indentation depth %d where depth %d was expected", first.depth, s.depth);
    if (first.root_leaf)
        return err_.fail(first.lineno, "a leaf without a condition is only allowed as the whole tree");
    const int attr = schema_.attribute_index(first.attr);
    if (attr < 0 || attr >= schema_.attribute_count())
        return err_.fail(first.lineno, "unknown attribute '%.*s'", static_cast<int>(first.attr.size()),
                         first.attr.data());
    if (attr > INT16_MAX)
        return err_.fail(first.lineno, "attribute '%.*s' has index %d, over %d",
                         static_cast<int>(first.attr.size()), first.attr.data(), attr, INT16_MAX);
    s.attr = attr;
    s.nominal = schema_.is_nominal(attr);
    J48Node& p = tree_.nodes_[s.parent];
    p.attr = static_cast<std::int16_t>(attr);
    p.kind = s.nominal ? J48NodeKind::nominal : J48NodeKind::numeric;
    if (!s.nominal) {
        if (first.op != Op::le)
            return err_.fail(first.lineno, "numeric attribute '%.*s': the first branch must be '<='",
                             static_cast<int>(first.attr.size()), first.attr.data());
        if (!j48_text::parse_double(first.value, p.threshold))
            return err_.fail(first.lineno, "threshold '%.*s' is not a number", static_cast<int>(first.value.size()),
                             first.value.data());
    } else if (first.op != Op::eq) {
        return err_.fail(first.lineno, "nominal attribute '%.*s' needs '=' branches",
                         static_cast<int>(first.attr.size()), first.attr.data());
    }
    return true;
}

bool J48Parser::check_branch(const Split& s, const TreeLine& ln, int branch, std::int16_t& edge_value) {
    const TreeLine& first = *s.first;
    if (ln.depth > s.depth)
        return err_.fail(ln.lineno, "indentation depth %d where depth %d was expected", ln.depth, s.depth);
    if (!s.nominal && branch == 2)
        return err_.fail(ln.lineno, "a numeric split has two branches; a third line at depth %d", s.depth);
    if (ln.attr != first.attr)
        return err_.fail(ln.lineno, "branch on '%.*s' where the split on '%.*s' (line %d) continues",
                         static_cast<int>(ln.attr.size()), ln.attr.data(), static_cast<int>(first.attr.size()),
                         first.attr.data(), first.lineno);
    edge_value = -1;
    if (!s.nominal) {
        const Op want = branch == 0 ? Op::le : Op::gt;
        if (ln.op != want || ln.value != first.value)
            return err_.fail(ln.lineno, "expected '%.*s %s %.*s' (the split at line %d)",
                             static_cast<int>(first.attr.size()), first.attr.data(), branch == 0 ? "<=" : ">",
                             static_cast<int>(first.value.size()), first.value.data(), first.lineno);
        return true;
    }
    if (ln.op != Op::eq)
        return err_.fail(ln.lineno, "nominal attribute '%.*s' needs '=' branches", static_cast<int>(ln.attr.size()),
                         ln.attr.data());
    const int v = schema_.value_index(s.attr, ln.value);
    if (v < 0)
        return err_.fail(ln.lineno, "attribute '%.*s' has no value '%.*s'", static_cast<int>(ln.attr.size()),
                         ln.attr.data(), static_cast<int>(ln.value.size()), ln.value.data());
    if (v > INT16_MAX)
        return err_.fail(ln.lineno, "value '%.*s' has index %d, over %d", static_cast<int>(ln.value.size()),
                         ln.value.data(), v, INT16_MAX);
    for (int c = tree_.nodes_[s.parent].first_child; c >= 0; c = tree_.nodes_[c].next_sibling)
        if (tree_.nodes_[c].edge_value == v)
            return err_.fail(ln.lineno, "'%.*s = %.*s' given twice (first at line %d)",
                             static_cast<int>(ln.attr.size()), ln.attr.data(), static_cast<int>(ln.value.size()),
                             ln.value.data(), tree_.nodes_[c].line);
    edge_value = static_cast<std::int16_t>(v);
    return true;
}

bool J48Parser::add_branch(const Split& s, const TreeLine& ln, int branch, std::int16_t edge_value,
                           int& prev_child) {
    const int child = new_node(ln.lineno);
    if (child < 0) return false;
    J48Node& c = tree_.nodes_[child];
    c.parent = static_cast<std::int16_t>(s.parent);
    c.edge_value = edge_value;
    c.edge_branch = s.nominal ? -1 : static_cast<std::int8_t>(branch);
    if (prev_child < 0)
        tree_.nodes_[s.parent].first_child = static_cast<std::int16_t>(child);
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
        return true;
    }
    if (pos_ >= lines_.size() || lines_[pos_].depth <= s.depth)
        return err_.fail(pos_ < lines_.size() ? lines_[pos_].lineno : ln.lineno + 1,
                         "the branch at line %d has neither a leaf nor a subtree at depth %d", ln.lineno,
                         s.depth + 1);
    return parse_split(s.depth + 1, child);
}

bool J48Parser::parse_split(int depth, int parent) {
    if (pos_ >= lines_.size())
        return err_.fail(last_lineno_ + 1, "tree ends where a branch at depth %d was expected", depth);
    Split s;
    s.first = &lines_[pos_];
    s.depth = depth;
    s.parent = parent;
    if (!open_split(s)) return false;
    int branch = 0;
    int prev_child = -1;
    while (pos_ < lines_.size() && lines_[pos_].depth >= depth) {
        const TreeLine& ln = lines_[pos_];
        std::int16_t edge_value = -1;
        if (!check_branch(s, ln, branch, edge_value)) return false;
        if (!add_branch(s, ln, branch, edge_value, prev_child)) return false;
        ++branch;
    }
    if (!s.nominal && branch != 2)
        return err_.fail(pos_ < lines_.size() ? lines_[pos_].lineno : last_lineno_ + 1,
                         "expected '%.*s > %.*s' to close the split at line %d",
                         static_cast<int>(s.first->attr.size()), s.first->attr.data(),
                         static_cast<int>(s.first->value.size()), s.first->value.data(), s.first->lineno);
    return true;
}

bool J48Parser::parse_trailer(const std::vector<std::string_view>& raw, std::size_t i) {
    using j48_text::trim;
    // "Number of Leaves  : \t5" then "Size of the tree : \t9", blank lines between.
    struct Want { const char* prefix; int value; const char* what; } wants[] = {
        {"Number of Leaves", tree_.leaves_, "leaves"}, {"Size of the tree", tree_.count_, "nodes"}};
    for (const Want& w : wants) {
        while (i < raw.size() && trim(raw[i]).empty()) ++i;
        if (i >= raw.size())
            return err_.fail(static_cast<int>(raw.size()), "file ends before '%s : N'", w.prefix);
        const int lineno = static_cast<int>(i) + 1;
        std::string_view s = trim(raw[i]);
        if (!j48_text::starts_with(s, w.prefix))
            return err_.fail(lineno, "expected '%s : N', got '%.*s'", w.prefix, static_cast<int>(s.size()), s.data());
        s = trim(s.substr(std::strlen(w.prefix)));
        long n = -1;
        if (s.empty() || s.front() != ':' || !j48_text::parse_int(trim(s.substr(1)), n))
            return err_.fail(lineno, "expected '%s : N' with a whole number N", w.prefix);
        if (n != w.value)
            return err_.fail(lineno, "'%s' says %ld but the tree has %d %s", w.prefix, n, w.value, w.what);
        ++i;
    }
    return true;
}

// "J48 pruned tree", dashes, an empty line; i ends on the tree's first line.
bool J48Parser::read_header(const std::vector<std::string_view>& raw, std::size_t& i) {
    using j48_text::trim;
    i = 0;
    while (i < raw.size() && trim(raw[i]) != "J48 pruned tree" && trim(raw[i]) != "J48 unpruned tree") ++i;
    if (i == raw.size())
        return err_.fail(raw.empty() ? 1 : last_lineno_, "no 'J48 pruned tree' (or 'J48 unpruned tree') header");
    ++i;
    if (i >= raw.size() || trim(raw[i]).empty() || trim(raw[i]).find_first_not_of('-') != std::string_view::npos)
        return err_.fail(static_cast<int>(i) + 1, "expected a line of dashes under the header");
    ++i;
    if (i >= raw.size() || !trim(raw[i]).empty())
        return err_.fail(static_cast<int>(i) + 1, "expected an empty line between the dashes and the tree");
    ++i;
    if (i >= raw.size() || raw[i].empty()) return err_.fail(static_cast<int>(i) + 1, "the tree is empty");
    return true;
}

bool J48Parser::run(std::string_view text) {
    const std::vector<std::string_view> raw = j48_text::split_lines(text);
    last_lineno_ = static_cast<int>(raw.size());
    int bad_line = 0, bad_col = 0;
    unsigned bad_byte = 0;
    if (!j48_text::check_bytes(text, bad_line, bad_col, bad_byte))
        return err_.fail(bad_line, "%s 0x%02X at column %d", bad_byte == 0 ? "NUL byte" : "control character",
                         bad_byte, bad_col);
    std::size_t i = 0;
    if (!read_header(raw, i)) return false;

    for (; i < raw.size() && !raw[i].empty(); ++i) {
        TreeLine ln;
        if (lines_.size() + 1 >= static_cast<std::size_t>(J48Tree::kMaxNodes))  // the root is one more
            return err_.fail(static_cast<int>(i) + 1, "tree needs more than %d nodes (J48Tree::kMaxNodes)",
                             J48Tree::kMaxNodes);
        if (!j48_text::split_tree_line(raw[i], static_cast<int>(i) + 1, ln, err_)) return false;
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
        return err_.fail(lines_[pos_].lineno, "line after the end of the tree (indentation depth %d)",
                         lines_[pos_].depth);
    return parse_trailer(raw, i);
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
    if (!util::read_regular_file(path, j48_text::kMaxModelBytes, text, error)) {
        clear();
        error = "model " + error;
        return false;
    }
    return parse(text, path, schema, error);
}

}  // namespace behaviors
