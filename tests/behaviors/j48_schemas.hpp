// The attribute schemas the J48 reader's tests (tests/behaviors/test_j48.cpp) and its fuzz target
// (tests/fuzz/fuzz_j48.cpp) read Weka's outputs with: iris (four numeric attributes) and
// weather.numeric (two nominal ones, to show the schema interface is not numeric-only).
// Header-only, so the fuzz target is still built from its own list of sources.
#pragma once
#include <string_view>

#include "behaviors/j48.hpp"

namespace j48_test {

inline const char* const kIrisNames[] = {"sepallength", "sepalwidth", "petallength", "petalwidth"};
inline const behaviors::NumericSchema kIris(kIrisNames, 4);

// weather.numeric: outlook {sunny, overcast, rainy}, temperature, humidity, windy {TRUE, FALSE}.
class WeatherSchema final : public behaviors::AttributeSchema {
public:
    int attribute_count() const override { return 4; }
    int attribute_index(std::string_view n) const override {
        for (int i = 0; i < 4; ++i)
            if (n == kNames[i]) return i;
        return -1;
    }
    const char* attribute_name(int i) const override { return kNames[i]; }
    bool is_nominal(int i) const override { return i == 0 || i == 3; }
    int value_index(int i, std::string_view v) const override {
        const char* const* vals = i == 0 ? kOutlook : kWindy;
        const int n = i == 0 ? 3 : 2;
        for (int k = 0; k < n; ++k)
            if (v == vals[k]) return k;
        return -1;
    }
    static constexpr const char* kNames[4] = {"outlook", "temperature", "humidity", "windy"};
    static constexpr const char* kOutlook[3] = {"sunny", "overcast", "rainy"};
    static constexpr const char* kWindy[2] = {"TRUE", "FALSE"};
};
inline const WeatherSchema kWeather;

}  // namespace j48_test
