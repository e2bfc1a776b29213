// Command-line helpers shared by the learner tools (j48, learners, avoid_train): Weka-style
// "-x 10" options, numbers checked whole, and the dataset read with its FILE:LINE errors.
#pragma once
#include <string>

namespace learn {

// Parses a whole-string integer / number; false on anything else.
bool parse_int_arg(const char* s, long& out);
bool parse_double_arg(const char* s, double& out);

}  // namespace learn
