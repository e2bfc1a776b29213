// The firmware's J48 reader (behaviors/j48.hpp) bound to a dataset's attributes, so a model that
// j48 -d wrote can be loaded and run on that dataset's rows.
#pragma once
#include "behaviors/j48.hpp"
#include "tools/learn/dataset.hpp"

namespace learn {

class DatasetSchema final : public behaviors::AttributeSchema {
public:
    explicit DatasetSchema(const Dataset& d) : d_(d) {}
    int attribute_count() const override { return d_.attribute_count(); }
    int attribute_index(std::string_view name) const override {
        for (int i = 0; i < d_.attribute_count(); ++i)
            if (i != d_.class_index && d_.attributes[static_cast<std::size_t>(i)].name == name) return i;
        return -1;
    }
    const char* attribute_name(int i) const override { return d_.attributes[static_cast<std::size_t>(i)].name.c_str(); }
    bool is_nominal(int i) const override { return d_.attributes[static_cast<std::size_t>(i)].nominal; }
    int value_index(int i, std::string_view v) const override { return d_.attributes[static_cast<std::size_t>(i)].value_index(v); }

private:
    const Dataset& d_;
};

}  // namespace learn
