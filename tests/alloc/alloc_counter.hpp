// Heap-allocation counter for the zero-allocation tests: arm it, run, read the count.
#pragma once
#include <atomic>

namespace alloc_counter {
extern std::atomic<long> g_allocations;
extern std::atomic<bool> g_armed;

struct Scope {
    Scope() { g_allocations = 0; g_armed = true; }
    ~Scope() { g_armed = false; }
    long count() const { return g_allocations.load(); }
};
}  // namespace alloc_counter
