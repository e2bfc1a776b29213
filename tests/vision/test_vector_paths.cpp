// Every vector path of this build (AVX2, AVX-512, NEON) against the portable code: resize, HUV and
// Bruce's lookup on all 2^24 colours and on the benchmark's frames, each test asserting that the
// path it names really ran. A path the CPU or build lacks is reported as skipped, never compared
// scalar against scalar.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "tests/vision/synth.hpp"
#include "vision/classifiers.hpp"
#include "vision/huv.hpp"
#include "vision/pipeline.hpp"
#include "vision/resize.hpp"
#include "vision/simd.hpp"

namespace {

using vision::Huv8;
using vision::Isa;
using vision::Rgb8;

// All 2^24 colours as one 4096 x 4096 image (row = r * 16 + g / 16).
const std::vector<Rgb8>& all_colours() {
    static const std::vector<Rgb8> all = [] {
        std::vector<Rgb8> v(1u << 24);
        for (std::uint32_t i = 0; i < v.size(); ++i)
            v[i] = Rgb8{static_cast<std::uint8_t>(i >> 16), static_cast<std::uint8_t>(i >> 8), static_cast<std::uint8_t>(i)};
        return v;
    }();
    return all;
}

bool same_bytes(const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; }

class VectorPath : public ::testing::TestWithParam<Isa> {
protected:
    void SetUp() override {
        if (!vision::isa_available(GetParam()))
            GTEST_SKIP() << vision::isa_name(GetParam()) << " is not available in this build or on this CPU";
    }
};

TEST_P(VectorPath, HuvEqualsPortableOnEveryColour) {
    const std::vector<Rgb8>& all = all_colours();
    std::vector<Huv8> fast(all.size()), slow(all.size());
    // Rows of 4096 are whole blocks; 4095 and 4080 leave tails for the narrower paths.
    for (int w : {4096, 4095, 4080}) {
        const vision::View<const Rgb8> src{all.data(), w, 4096, 4096};
        Isa used = Isa::portable;
        ASSERT_TRUE(vision::rgb_to_huv(src, vision::View<Huv8>{fast.data(), w, 4096, 4096}, GetParam(), &used));
        ASSERT_EQ(used, GetParam());
        vision::rgb_to_huv_portable(src, vision::View<Huv8>{slow.data(), w, 4096, 4096});
        for (int y = 0; y < 4096; ++y)
            ASSERT_TRUE(same_bytes(&fast[y * 4096], &slow[y * 4096], sizeof(Huv8) * w)) << "width " << w << " row " << y;
    }
}

TEST_P(VectorPath, ResizeEqualsPortableOnEveryColour) {
    // The all-colours image (every 2x2 block mixes four colours) and random images of odd widths.
    const std::vector<Rgb8>& all = all_colours();
    std::vector<Rgb8> fast(1u << 22), slow(1u << 22);
    for (int w : {4096, 4094, 4064, 38}) {
        const vision::View<const Rgb8> src{all.data(), w, 4096, 4096};
        Isa used = Isa::portable;
        ASSERT_TRUE(vision::resize_box(src, 2, vision::View<Rgb8>{fast.data(), w / 2, 2048, 2048}, GetParam(), &used));
        ASSERT_EQ(used, GetParam());
        vision::resize2_portable(src, vision::View<Rgb8>{slow.data(), w / 2, 2048, 2048});
        for (int y = 0; y < 2048; ++y)
            ASSERT_TRUE(same_bytes(&fast[y * 2048], &slow[y * 2048], sizeof(Rgb8) * (w / 2))) << "width " << w << " row " << y;
    }
    std::mt19937 rng(7);
    std::vector<Rgb8> noise(640 * 480);
    for (Rgb8& p : noise) p = Rgb8{static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng())};
    for (int w : {160, 638, 100, 34}) {
        const vision::View<const Rgb8> src{noise.data(), w, 480, 640};
        ASSERT_TRUE(vision::resize_box(src, 2, vision::View<Rgb8>{fast.data(), w / 2, 240, 320}, GetParam()));
        vision::resize2_portable(src, vision::View<Rgb8>{slow.data(), w / 2, 240, 320});
        for (int y = 0; y < 240; ++y)
            ASSERT_TRUE(same_bytes(&fast[y * 320], &slow[y * 320], sizeof(Rgb8) * (w / 2))) << "width " << w;
    }
}

// The portable loops themselves: on x86-64 and arm64 they run blocks of 16 pixels written for the
// auto-vectoriser (vision/autovec.hpp), a row's last pixels and other targets the pixel form.
// Both must give the single-pixel reference's bytes, whatever column a row starts from.
TEST(PortablePath, HuvBlocksEqualThePixelFormOnEveryColour) {
    const std::vector<Rgb8>& all = all_colours();
    std::vector<Huv8> out(all.size());
    for (int from : {0, 5}) {
        const int w = from == 0 ? 4096 : 4093;  // whole blocks, then blocks from column 5 and a tail
        vision::rgb_to_huv_portable(vision::View<const Rgb8>{all.data(), w, 4096, 4096},
                                    vision::View<Huv8>{out.data(), w, 4096, 4096}, from);
        for (int y = 0; y < 4096; ++y)
            for (int x = from; x < w; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * 4096 + x;
                const Huv8 want = vision::rgb_to_huv(all[i]);
                ASSERT_TRUE(out[i].h == want.h && out[i].u == want.u && out[i].v == want.v)
                    << "colour " << int(all[i].r) << " " << int(all[i].g) << " " << int(all[i].b) << " from " << from;
            }
    }
}

TEST(PortablePath, ResizeBlocksEqualTheRoundedMeanOfEachBox) {
    // The all-colours image (every box mixes four colours, every byte value meets every other in
    // the sums) and noise, at widths with and without a tail, from column 0 and from column 3.
    std::mt19937 rng(11);
    std::vector<Rgb8> noise(640 * 64);
    for (Rgb8& p : noise) p = Rgb8{static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng())};
    struct Case { const Rgb8* data; int w, h, stride; };
    const Case cases[] = {{all_colours().data(), 4096, 4096, 4096}, {all_colours().data(), 4090, 512, 4096},
                          {noise.data(), 160, 64, 640}, {noise.data(), 638, 64, 640}, {noise.data(), 30, 64, 640}};
    std::vector<Rgb8> out(2048 * 2048);
    for (const Case& c : cases)
        for (int from : {0, 3}) {
            const int ow = c.w / 2, oh = c.h / 2;
            vision::resize2_portable(vision::View<const Rgb8>{c.data, c.w, c.h, c.stride}, vision::View<Rgb8>{out.data(), ow, oh, ow}, from);
            for (int y = 0; y < oh; ++y)
                for (int x = from; x < ow; ++x) {
                    const Rgb8* p = c.data + static_cast<std::size_t>(2 * y) * c.stride + 2 * x;
                    const Rgb8* q = p + c.stride;
                    const Rgb8 o = out[static_cast<std::size_t>(y) * ow + x];
                    ASSERT_EQ(o.r, (p[0].r + p[1].r + q[0].r + q[1].r + 2) / 4) << "width " << c.w << " x " << x << " y " << y;
                    ASSERT_EQ(o.g, (p[0].g + p[1].g + q[0].g + q[1].g + 2) / 4) << "width " << c.w << " x " << x << " y " << y;
                    ASSERT_EQ(o.b, (p[0].b + p[1].b + q[0].b + q[1].b + 2) / 4) << "width " << c.w << " x " << x << " y " << y;
                }
        }
}

vision::Thresholds random_thresholds(std::mt19937& rng) {
    vision::Thresholds t;
    for (int k = 0; k < vision::kMaxClasses; ++k) {
        t.cls[k].enabled = rng() % 4 != 0;
        for (int c = 0; c < 6; ++c) {
            std::uint8_t a = static_cast<std::uint8_t>(rng() % 120), b = static_cast<std::uint8_t>(135 + rng() % 121);
            if (rng() % 5 == 0) std::swap(a, b);  // wrapped ranges too
            t.cls[k].lo[c] = a;
            t.cls[k].hi[c] = b;
        }
    }
    return t;
}

TEST_P(VectorPath, BruceEqualsTableLookupOnEveryColour) {
    vision::BruceClassifier probe;
    probe.set_isa(GetParam());
    // The Bruce lookup has no AVX2 kernel (AVX2 machines look it up in the tables) and armhf's
    // NEON has no 64-byte TBL: there the path is the portable one by design, and said so.
    const std::vector<Rgb8>& all = all_colours();
    const vision::View<const Rgb8> rgb{all.data(), 4096, 4096, 4096};
    std::vector<Huv8> huv(all.size());
    vision::rgb_to_huv_portable(rgb, vision::View<Huv8>{huv.data(), 4096, 4096, 4096});
    std::vector<std::uint8_t> fast(all.size()), slow(all.size());
    std::mt19937 rng(8);
    long nonzero = 0;
    for (int it = 0; it < 4; ++it) {
        const int w = it == 0 ? 4096 : 4096 - 1 - static_cast<int>(rng() % 63);
        vision::BruceClassifier b;
        b.configure(it == 0 ? vision::default_thresholds() : random_thresholds(rng));
        b.set_isa(GetParam());
        const vision::View<const Rgb8> r{all.data(), w, 4096, 4096};
        const vision::View<const Huv8> h{huv.data(), w, 4096, 4096};
        b.classify(r, h, vision::View<std::uint8_t>{fast.data(), w, 4096, 4096});
        const bool has_kernel = GetParam() == Isa::avx512 || (GetParam() == Isa::neon && sizeof(void*) == 8);
        ASSERT_EQ(b.last_isa(), has_kernel ? GetParam() : Isa::portable);
        b.classify_portable(r, h, vision::View<std::uint8_t>{slow.data(), w, 4096, 4096});
        for (int y = 0; y < 4096; ++y) {
            ASSERT_TRUE(same_bytes(&fast[y * 4096], &slow[y * 4096], w)) << "it " << it << " row " << y;
            for (int x = 0; x < w; x += 7) nonzero += slow[y * 4096 + x] != 0;
        }
    }
    EXPECT_GT(nonzero, 100000);  // not two empty maps
}

// The benchmark's 16 frames (tests/bench/bench_vision.cpp: seed 100, a line in every frame)
// through two pipelines, one on this path, one portable: the same work images, class maps and
// Percepts, byte for byte.
TEST_P(VectorPath, PipelineEqualsPortableOnTheBenchmarkFrames) {
    static vision::Pipeline fast, slow;
    vision::VisionConfig cf, cs;
    cf.simd_auto = cs.simd_auto = false;
    cf.simd = GetParam();
    cs.simd = Isa::portable;
    ASSERT_TRUE(fast.init(cf));
    ASSERT_TRUE(slow.init(cs));
    static vision::CaptureImage cap;
    std::mt19937 rng(100);
    for (int i = 0; i < 16; ++i) {
        synth::Scene s = synth::random_scene(rng);
        s.line = true;
        synth::render(s, cap, 160, 120, 100 + i);
        vision::Percept a, b;
        fast.process(vision::view(static_cast<const vision::CaptureImage&>(cap)), i, a);
        slow.process(vision::view(static_cast<const vision::CaptureImage&>(cap)), i, b);
        ASSERT_EQ(fast.isa_used().resize, GetParam());
        ASSERT_EQ(fast.isa_used().huv, GetParam());
        ASSERT_EQ(slow.isa_used().resize, Isa::portable);
        for (int y = 0; y < 60; ++y) {
            ASSERT_TRUE(same_bytes(fast.work_rgb().row(y), slow.work_rgb().row(y), 80 * sizeof(Rgb8))) << i;
            ASSERT_TRUE(same_bytes(fast.work_huv().row(y), slow.work_huv().row(y), 80 * sizeof(Huv8))) << i;
            ASSERT_TRUE(same_bytes(fast.class_map().row(y), slow.class_map().row(y), 80)) << i;
        }
        EXPECT_TRUE(a.line_seen) << i;
        EXPECT_TRUE(same_bytes(&a.line_features, &b.line_features, sizeof a.line_features)) << i;
        EXPECT_EQ(a.ball.area_px, b.ball.area_px);
        EXPECT_EQ(a.wall.n, b.wall.n);
    }
}

INSTANTIATE_TEST_SUITE_P(Isa, VectorPath, ::testing::Values(Isa::avx2, Isa::avx512, Isa::neon),
                         [](const ::testing::TestParamInfo<Isa>& i) { return std::string(vision::isa_name(i.param)); });

// The path a default pipeline runs is the best one this CPU and build have, and it is the one
// the CPU's features promise: a machine with AVX-512 VBMI must not quietly run AVX2 or portable.
TEST(VectorPaths, TheDefaultPipelineRunsTheBestPathOfThisCpu) {
#if defined(__x86_64__)
    const Isa expect = __builtin_cpu_supports("avx512vbmi") && __builtin_cpu_supports("avx512bw") &&
                               __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx2")
                           ? Isa::avx512
                           : __builtin_cpu_supports("avx2") ? Isa::avx2 : Isa::portable;
#elif defined(__aarch64__) || defined(__ARM_NEON)
    const Isa expect = Isa::neon;
#else
    const Isa expect = Isa::portable;
#endif
    EXPECT_EQ(vision::best_isa(), expect) << vision::isa_name(vision::best_isa());
    static vision::Pipeline p;
    ASSERT_TRUE(p.init(vision::VisionConfig{}));
    EXPECT_EQ(p.isa(), expect);
    static vision::CaptureImage cap;
    synth::render(synth::Scene{}, cap, 160, 120, 1);
    vision::Percept out;
    p.process(vision::view(static_cast<const vision::CaptureImage&>(cap)), 0, out);
    EXPECT_EQ(p.isa_used().resize, expect);
    EXPECT_EQ(p.isa_used().huv, expect);
    const bool bruce_kernel = expect == Isa::avx512 || (expect == Isa::neon && sizeof(void*) == 8);
    EXPECT_EQ(p.isa_used().classify, bruce_kernel ? expect : Isa::portable);
    std::printf("[ vector   ] this CPU runs resize %s, HUV %s, Bruce %s\n", vision::isa_name(p.isa_used().resize),
                vision::isa_name(p.isa_used().huv), vision::isa_name(p.isa_used().classify));
}

TEST(VectorPaths, APathThisCpuLacksIsRefusedAtInit) {
    for (Isa i : {Isa::avx2, Isa::avx512, Isa::neon}) {
        if (vision::isa_available(i)) continue;
        static vision::Pipeline p;
        vision::VisionConfig c;
        c.simd_auto = false;
        c.simd = i;
        const char* err = nullptr;
        EXPECT_FALSE(p.init(c, &err)) << vision::isa_name(i);
        ASSERT_NE(err, nullptr);
        EXPECT_NE(std::strstr(err, "simd"), nullptr);
    }
    vision::VisionConfig portable;
    portable.simd_auto = false;
    portable.simd = Isa::portable;
    static vision::Pipeline q;
    EXPECT_TRUE(q.init(portable));
    EXPECT_EQ(q.isa(), Isa::portable);
}

TEST(VectorPaths, NamesParse) {
    bool is_auto = false;
    Isa isa = Isa::portable;
    EXPECT_TRUE(vision::parse_isa("auto", is_auto, isa));
    EXPECT_TRUE(is_auto);
    for (Isa i : {Isa::portable, Isa::avx2, Isa::avx512, Isa::neon}) {
        ASSERT_TRUE(vision::parse_isa(vision::isa_name(i), is_auto, isa));
        EXPECT_FALSE(is_auto);
        EXPECT_EQ(isa, i);
    }
    EXPECT_FALSE(vision::parse_isa("sse2", is_auto, isa));
}

}  // namespace
