// The precompiled header of the test objects (Makefile, TEST_PCH): what most tests/<area>/*.cpp
// include, parsed once per build instead of once per file. Headers only, nothing of ours: a test
// still includes what it uses, and builds without it (make PCH=0, and every cross build).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
