// Runs the vision pipeline over the benchmark's 16 frames (tests/bench/bench_vision.cpp's set:
// seed 100, a line in every frame) FRAMES times round, on the portable code or the best vector
// path, so an instruction counter (qemu -singlestep -d exec: `make vision-insn`) can give the
// instructions per frame as count(FRAMES) - count(0), divided by FRAMES. Prints a checksum of
// the Percepts so both paths can be seen to compute the same. `vision_insn --write FILE` renders
// the frames into FILE once, so the counted runs read them instead of rendering them again.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include "tests/vision/synth.hpp"
#include "vision/pipeline.hpp"

int main(int argc, char** argv) {
    static vision::CaptureImage cap[16];
    if (argc == 3 && std::strcmp(argv[1], "--write") == 0) {
        std::mt19937 rng(100);
        for (int i = 0; i < 16; ++i) {
            synth::Scene s = synth::random_scene(rng);
            s.line = true;
            synth::render(s, cap[i], 160, 120, 100 + i);
        }
        std::FILE* f = std::fopen(argv[2], "wb");
        if (!f || std::fwrite(cap, sizeof cap, 1, f) != 1 || std::fclose(f) != 0) {
            std::fprintf(stderr, "vision_insn: cannot write %s\n", argv[2]);
            return 1;
        }
        return 0;
    }
    if (argc != 4 || (std::strcmp(argv[3], "portable") != 0 && std::strcmp(argv[3], "best") != 0)) {
        std::fprintf(stderr, "usage: vision_insn --write FILE | vision_insn FILE FRAMES portable|best\n");
        return 2;
    }
    std::FILE* f = std::fopen(argv[1], "rb");
    if (!f || std::fread(cap, sizeof cap, 1, f) != 1) {
        std::fprintf(stderr, "vision_insn: cannot read %s (write it with --write)\n", argv[1]);
        return 1;
    }
    std::fclose(f);
    const long frames = std::strtol(argv[2], nullptr, 10);
    static vision::Pipeline p;
    vision::VisionConfig cfg;
    cfg.simd_auto = std::strcmp(argv[3], "best") == 0;
    cfg.simd = vision::Isa::portable;
    if (!p.init(cfg)) return 1;
    unsigned sum = 0;
    for (long k = 0; k < frames; ++k) {
        vision::Percept out;
        p.process(vision::view(static_cast<const vision::CaptureImage&>(cap[k % 16])), k, out);
        sum = sum * 31u + static_cast<unsigned>(out.line.area_px + out.ball.area_px + out.wall.n);
    }
    std::printf("%s (resize %s, HUV %s, classify %s): %ld frames, checksum %u\n", vision::isa_name(p.isa()),
                vision::isa_name(p.isa_used().resize), vision::isa_name(p.isa_used().huv),
                vision::isa_name(p.isa_used().classify), frames, sum);
    return 0;
}
