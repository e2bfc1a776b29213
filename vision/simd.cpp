// The vector path registry: what this build and CPU offer.
#include "vision/simd.hpp"

#include <cstring>
#include <initializer_list>

#include "vision/simd_neon.hpp"
#include "vision/simd_x86.hpp"

namespace vision {

bool isa_available(Isa isa) {
    switch (isa) {
        case Isa::portable: return true;
        case Isa::avx2: return simd::have_avx2();
        case Isa::avx512: return simd::have_avx512vbmi() && simd::have_avx2();
        case Isa::neon: return simd::have_neon();
    }
    return false;
}

Isa best_isa() {
    if (isa_available(Isa::avx512)) return Isa::avx512;
    if (isa_available(Isa::avx2)) return Isa::avx2;
    if (isa_available(Isa::neon)) return Isa::neon;
    return Isa::portable;
}

const char* isa_name(Isa isa) {
    switch (isa) {
        case Isa::portable: return "portable";
        case Isa::avx2: return "avx2";
        case Isa::avx512: return "avx512";
        case Isa::neon: return "neon";
    }
    return "?";
}

bool parse_isa(const char* name, bool& is_auto, Isa& isa) {
    is_auto = std::strcmp(name, "auto") == 0;
    if (is_auto) return true;
    for (Isa i : {Isa::portable, Isa::avx2, Isa::avx512, Isa::neon})
        if (std::strcmp(name, isa_name(i)) == 0) {
            isa = i;
            return true;
        }
    return false;
}

}  // namespace vision
