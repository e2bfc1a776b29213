// Thresholds from labelled pixels (tools/calibrate): per class and channel, the range holding all
// but a small share of the class's samples; hue as the shortest arc on the colour circle.
// Offline code: it keeps its samples in a std::vector and never runs in the cycle.
#pragma once
#include <cstdint>
#include <vector>

#include "vision/classifier.hpp"
#include "vision/image.hpp"

namespace vision {

// Label values in a label map: 0 = background, 1 + class index = that class, 255 = ignore.
constexpr std::uint8_t kLabelIgnore = 255;

class ThresholdCalibrator {
public:
    // Adds every pixel of one image with its label map (same size). false when the sizes differ
    // or a label is neither 0, 255 nor 1..kMaxClasses (*bad_x, *bad_y say where).
    bool add(View<const Rgb8> rgb, View<const std::uint8_t> labels, int* bad_x = nullptr,
             int* bad_y = nullptr);
    // Ranges that keep (1 - 2 * tail) of each labelled class per channel (tail in [0, 0.25]),
    // then widened by margin levels on both sides (lighting not in the samples); classes
    // without samples stay disabled.
    Thresholds derive(double tail, int margin = 0) const;
    std::int64_t samples(int cls) const { return count_[cls]; }

    // Per class on everything added: recall = labelled pixels classified into the class,
    // precision = pixels classified into it that carry its label.
    struct Score {
        double recall = 0, precision = 0;
        std::int64_t labelled = 0, claimed = 0;
    };
    Score score(const Thresholds& t, int cls) const;

private:
    struct Sample {
        Rgb8 rgb;
        std::uint8_t label;
    };
    std::int64_t hist_[kMaxClasses][6][256] = {};
    std::int64_t count_[kMaxClasses] = {};
    std::vector<Sample> samples_;
};

}  // namespace vision
