// logtool plot: trajectory, stage times with budgets, behaviour timeline, command and speed.
#pragma once
#include <string>

#include "tools/log/log_data.hpp"

namespace logtool {

bool write_plot(const LogData& log, const std::string& path, std::string& error);

}  // namespace logtool
