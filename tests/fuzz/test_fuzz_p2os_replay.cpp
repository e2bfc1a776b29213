// The P2OS fuzz target's invariants in the ordinary test run (g++, no libFuzzer): the seed
// corpus plus deterministic random and mutated inputs through p2os_fuzz_one(), which aborts
// on a broken invariant. Run from the repository root (as `make test` does).
#include <gtest/gtest.h>

#include <dirent.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int p2os_fuzz_one(const std::uint8_t* data, std::size_t size);

namespace {
const char* const kCorpus = "tests/fuzz/corpus_p2os";

std::vector<std::vector<std::uint8_t>> load_corpus() {
    std::vector<std::vector<std::uint8_t>> out;
    DIR* d = opendir(kCorpus);
    if (!d) return out;
    while (dirent* e = readdir(d)) {
        if (e->d_name[0] == '.') continue;
        std::ifstream f(std::string(kCorpus) + "/" + e->d_name, std::ios::binary);
        out.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    }
    closedir(d);
    return out;
}
}  // namespace

TEST(P2osFuzzReplay, SeedCorpusKeepsTheInvariants) {
    const auto corpus = load_corpus();
    ASSERT_GE(corpus.size(), 5u) << kCorpus << ": seed corpus missing (run from the repo root)";
    for (const auto& c : corpus) EXPECT_EQ(p2os_fuzz_one(c.data(), c.size()), 0);
}

TEST(P2osFuzzReplay, MutatedAndRandomInputsKeepTheInvariants) {
    const auto corpus = load_corpus();
    ASSERT_FALSE(corpus.empty()) << kCorpus;
    std::mt19937 rng(99);
    for (int i = 0; i < 20000; ++i) {
        std::vector<std::uint8_t> in;
        if (i % 2 == 0) {
            in = corpus[rng() % corpus.size()];
            const int edits = 1 + static_cast<int>(rng() % 8);
            for (int k = 0; k < edits && !in.empty(); ++k) {
                const std::size_t at = rng() % in.size();
                switch (rng() % 3) {
                    case 0: in[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8)); break;
                    case 1: in.insert(in.begin() + static_cast<long>(at), static_cast<std::uint8_t>(rng())); break;
                    default: in.erase(in.begin() + static_cast<long>(at)); break;
                }
            }
        } else {
            in.resize(rng() % 600);
            for (auto& b : in) {
                const std::uint32_t r = rng() % 8;
                b = r == 0 ? 0xFA : r == 1 ? 0xFB : static_cast<std::uint8_t>(rng());
            }
        }
        ASSERT_EQ(p2os_fuzz_one(in.data(), in.size()), 0);
    }
}
