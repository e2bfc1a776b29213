// See args.hpp.
#include "tools/cli/args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace cli {

bool int_arg(const char* tool, const char* opt, const char* text, long long lo, long long hi, long long& out) {
    bool ok = text && *text && (*text == '-' || (*text >= '0' && *text <= '9'));
    long long v = 0;
    if (ok) {
        char* end = nullptr;
        errno = 0;
        v = std::strtoll(text, &end, 10);
        ok = errno == 0 && *end == '\0' && end != text && v >= lo && v <= hi;
    }
    if (!ok) {
        std::fprintf(stderr, "%s: %s \"%s\": not an integer in [%lld, %lld]\n", tool, opt, text ? text : "", lo, hi);
        return false;
    }
    out = v;
    return true;
}

bool real_arg(const char* tool, const char* opt, const char* text, double lo, double hi, double& out) {
    bool ok = text && *text && !(*text == ' ' || *text == '\t' || *text == '\n');
    double v = 0;
    if (ok) {
        char* end = nullptr;
        errno = 0;
        v = std::strtod(text, &end);
        ok = errno == 0 && *end == '\0' && end != text && std::isfinite(v) && v >= lo && v <= hi;
    }
    if (!ok) {
        std::fprintf(stderr, "%s: %s \"%s\": not a number in [%g, %g]\n", tool, opt, text ? text : "", lo, hi);
        return false;
    }
    out = v;
    return true;
}

}  // namespace cli
