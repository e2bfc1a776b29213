// logtool csv: one row a cycle with named columns.
#pragma once
#include <cstdio>

#include "tools/log/log_data.hpp"

namespace logtool {

void write_csv(const LogData& log, std::FILE* out);

}  // namespace logtool
