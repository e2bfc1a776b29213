// Which implementation of the three vector stages (2x2 resize, RGB -> HUV, Bruce's lookup) runs:
// the portable C++ or a vector path of this build and CPU. Every path gives the same bytes
// (tests/vision/test_color.cpp). A pipeline chooses its path at init (VisionConfig::simd); there
// is no process-wide switch.
#pragma once
#include <cstdint>

namespace vision {

enum class Isa : std::uint8_t {
    portable = 0,  // plain C++ (written so the compiler may vectorise it)
    avx2,          // x86-64, chosen at run time when the CPU has AVX2
    avx512,        // x86-64 with AVX-512 BW + VBMI (chosen at run time; tails run AVX2 / portable)
    neon,          // arm64 (always), armhf when built with NEON; chosen at build time
};

// The fastest path this build offers on this CPU: avx512 > avx2 > portable on x86-64, neon on
// arm64 (and armhf built with -mfpu=neon), else portable.
Isa best_isa();
// Whether this build and CPU can run `isa` (portable always can).
bool isa_available(Isa isa);
const char* isa_name(Isa isa);  // "portable", "avx2", "avx512", "neon"
// "auto" (= best_isa()) or one of the names; false when the name is none of them.
bool parse_isa(const char* name, bool& is_auto, Isa& isa);

// What a frame's vector stages ran (the path that did the bulk of each row; a row's last few
// pixels may be finished by a narrower path).
struct IsaUsed {
    Isa resize = Isa::portable;
    Isa huv = Isa::portable;
    Isa classify = Isa::portable;  // Bruce's lookup (linear and ALife are portable code)
};

}  // namespace vision
