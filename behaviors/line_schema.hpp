// Binds the wall-line region's features (vision::LineFeatures) to the attribute names of the
// thesis's avoid tree, so a J48 file naming them can be read and evaluated on a Percept.
#pragma once
#include "behaviors/j48.hpp"
#include "vision/percept.hpp"

namespace behaviors {

constexpr int kLineAttributeCount = 11;

// Schema of the line features: dRoundness dCompactness dConvexity dPhi dContLength dMeanLength
// dsrRow21 dsrColumn21 dicRow dicColumn (the thesis's ten) and dicRadius (available to a tree
// trained in simulation). Attribute index i is values[i] of line_feature_values().
const AttributeSchema& line_feature_schema();

// The features as the tree's input vector, in schema order.
void line_feature_values(const vision::LineFeatures& f, double (&values)[kLineAttributeCount]);

}  // namespace behaviors
