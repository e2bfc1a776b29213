// Weka J48 decision trees: a strict reader of J48's printed tree text into a fixed node pool, and
// classification that routes values exactly as J48 does (numeric: branch 0 when x <= threshold).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace behaviors {

// Tells the parser which attribute names exist and where their values sit in the input vector,
// so the parser is not tied to one feature struct (LineFeatures is one binding, see avoid.hpp).
class AttributeSchema {
public:
    virtual ~AttributeSchema() = default;
    virtual int attribute_count() const = 0;
    virtual int attribute_index(std::string_view name) const = 0;  // -1: no such attribute
    virtual const char* attribute_name(int index) const = 0;
    // Nominal attributes carry a value index in the input vector (0, 1, ... as a double).
    virtual bool is_nominal(int index) const {
        (void)index;
        return false;
    }
    virtual int value_index(int index, std::string_view value) const {
        (void)index;
        (void)value;
        return -1;
    }
};

// The common case: all attributes numeric, named by a fixed table (the table must outlive it).
class NumericSchema final : public AttributeSchema {
public:
    NumericSchema(const char* const* names, int count) : names_(names), count_(count) {}
    int attribute_count() const override { return count_; }
    int attribute_index(std::string_view name) const override;
    const char* attribute_name(int index) const override { return names_[index]; }

private:
    const char* const* names_;
    int count_;
};

enum class J48NodeKind : std::uint8_t { leaf, numeric, nominal };

// One tree node. The edge that leads to a node is stored in the node (as Weka prints it: the
// condition and, for a leaf, its label on one line); `line` is that line in the source file.
struct J48Node {
    double threshold = 0;        // numeric split: branch 0 when x <= threshold
    float weight = 0;            // leaf: training weight that reached it, as printed (n)
    float errors = 0;            // leaf: misclassified training weight, as printed (/err)
    std::int32_t line = 0;
    std::int16_t attr = -1;      // split attribute (internal nodes)
    std::int16_t cls = -1;       // leaf: class index
    std::int16_t parent = -1;
    std::int16_t first_child = -1;
    std::int16_t next_sibling = -1;
    std::int16_t edge_value = -1;  // reached by nominal value edge_value of the parent's attribute
    std::int8_t edge_branch = -1;  // numeric parent: 0 = "<=", 1 = ">"
    J48NodeKind kind = J48NodeKind::leaf;
};

class J48Tree {
public:
    // Compile-time capacities: a file needing more is rejected with a FILE:LINE error.
    static constexpr int kMaxNodes = 511;
    static constexpr int kMaxClasses = 8;
    static constexpr int kMaxLabelChars = 32;
    static constexpr double kSmall = 1e-6;  // Weka's Utils.SMALL, used by J48's routing

    // Reads Weka's printed tree ("J48 pruned tree", dashes, the tree, "Number of Leaves",
    // "Size of the tree"); lines before the header and after the trailer are ignored, so Weka's
    // whole output file is accepted. On error returns false with "NAME:LINE: message" in error
    // and leaves the tree empty.
    bool parse(std::string_view text, const char* name, const AttributeSchema& schema,
               std::string& error);
    // Reads the file at path, then parse() (init-time: allocates a buffer for the text). The
    // path must name a regular file of at most 1 MiB: "model PATH: is a directory, ..." else.
    // Also refused, with NAME:LINE: NUL bytes and control characters (tab and CRLF excepted),
    // leaf weights over 1e12, a nominal value given twice in one split, schema indexes over
    // INT16_MAX.
    bool load(const char* path, const AttributeSchema& schema, std::string& error);

    bool empty() const { return count_ == 0; }
    // Class index for the values x[0..attribute_count), or -1 when the route met a missing
    // value (NaN, or a nominal value no branch has: any value that is not a whole number in
    // [0, 32767], infinities included, is no branch's): the caller counts that outcome.
    int classify(const double* x) const;
    // Node index of the leaf x reaches, or -1 as above.
    int leaf_of(const double* x) const;

    int node_count() const { return count_; }
    int leaf_count() const { return leaves_; }
    const J48Node& node(int i) const { return nodes_[i]; }
    int class_count() const { return classes_; }
    const char* class_label(int c) const { return labels_[c]; }
    int class_index(std::string_view label) const;  // -1: not a class of this tree
    int attribute_count() const { return attributes_; }
    // False when the conditions on the way to node i contradict each other (a numeric
    // attribute bounded above by one ancestor and below, higher, by another): no input reaches
    // it, which J48 itself never prints but a hand-edited tree can contain.
    bool reachable(int i) const;

private:
    void clear();

    J48Node nodes_[kMaxNodes];
    char labels_[kMaxClasses][kMaxLabelChars + 1] = {};
    int count_ = 0;
    int leaves_ = 0;
    int classes_ = 0;
    int attributes_ = 0;
    friend class J48Parser;
};

}  // namespace behaviors
