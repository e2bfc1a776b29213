// See options.hpp.
#include "tools/learn/options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace learn {

bool parse_int_arg(const char* s, long& out) {
    if (!s || !*s) return false;
    char* end = nullptr;
    errno = 0;
    out = std::strtol(s, &end, 10);
    return errno == 0 && *end == '\0';
}

bool parse_double_arg(const char* s, double& out) {
    if (!s || !*s) return false;
    char* end = nullptr;
    out = std::strtod(s, &end);
    return *end == '\0' && std::isfinite(out);
}

}  // namespace learn
