// The LineFeatures <-> attribute-name binding used by the avoid tree.
#include "behaviors/line_schema.hpp"

namespace behaviors {
namespace {

const char* const kNames[kLineAttributeCount] = {
    "dRoundness", "dCompactness", "dConvexity", "dPhi",   "dContLength", "dMeanLength",
    "dsrRow21",   "dsrColumn21",  "dicRow",     "dicColumn", "dicRadius"};

const NumericSchema kSchema(kNames, kLineAttributeCount);

}  // namespace

const AttributeSchema& line_feature_schema() { return kSchema; }

void line_feature_values(const vision::LineFeatures& f, double (&v)[kLineAttributeCount]) {
    v[0] = f.roundness;
    v[1] = f.compactness;
    v[2] = f.convexity;
    v[3] = f.phi;
    v[4] = f.cont_length;
    v[5] = f.mean_length;
    v[6] = f.sr_row2;
    v[7] = f.sr_col2;
    v[8] = f.ic_row;
    v[9] = f.ic_col;
    v[10] = f.ic_radius;
}

}  // namespace behaviors
