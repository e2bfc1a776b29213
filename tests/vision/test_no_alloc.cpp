// Pipeline::process allocates nothing after init, for each classifier (global operator new is
// counted in this test binary; the lead's tests/alloc covers the whole firmware cycle).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "tests/vision/synth.hpp"
#include "vision/pipeline.hpp"

namespace {
std::atomic<long> g_news{0};
}  // namespace

void* operator new(std::size_t n) {
    g_news.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
    g_news.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

TEST(NoAlloc, ProcessAllocatesNothingAfterInit) {
    static vision::CaptureImage frames[8];
    std::mt19937 rng(51);
    for (int i = 0; i < 8; ++i) synth::render(synth::random_scene(rng), frames[i], 160, 120, i);
    for (auto kind : {vision::ClassifierKind::linear, vision::ClassifierKind::bruce, vision::ClassifierKind::alife}) {
        static vision::Pipeline p;
        vision::VisionConfig cfg;
        cfg.classifier = kind;
        ASSERT_TRUE(p.init(cfg));
        vision::Percept out;
        const long before = g_news.load();
        for (int i = 0; i < 50; ++i) p.process(vision::view(static_cast<const vision::CaptureImage&>(frames[i % 8])), i, out);
        // A wrong-size frame takes the error path: still nothing allocated.
        p.process(vision::View<const vision::Rgb8>{frames[0].px, 150, 120, 160}, 99, out);
        EXPECT_EQ(g_news.load(), before) << static_cast<int>(kind);
    }
    // The counter works: an allocation is seen.
    const long before = g_news.load();
    int* x = new int(3);
    EXPECT_EQ(g_news.load(), before + 1);
    delete x;
}

}  // namespace
