// Pipeline::process allocates nothing after init, for each classifier (heap allocations counted
// by the project's counter, tests/alloc; tests/alloc covers the whole firmware cycle).
#include <gtest/gtest.h>

#include <random>

#include "tests/alloc/alloc_counter.hpp"
#include "tests/vision/synth.hpp"
#include "vision/pipeline.hpp"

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
        long allocations = 0;
        {
            alloc_counter::Scope scope;
            for (int i = 0; i < 50; ++i)
                p.process(vision::view(static_cast<const vision::CaptureImage&>(frames[i % 8])), i, out);
            // A wrong-size frame takes the error path: still nothing allocated.
            p.process(vision::View<const vision::Rgb8>{frames[0].px, 150, 120, 160}, 99, out);
            allocations = scope.count();
        }
        EXPECT_EQ(allocations, 0) << static_cast<int>(kind);
    }
    // The counter works: an allocation is seen.
    alloc_counter::Scope scope;
    int* x = new int(3);
    const long seen = scope.count();
    delete x;
    EXPECT_GE(seen, 1);
}

}  // namespace
