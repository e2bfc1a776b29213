// Links the project's heap-allocation counter (tests/alloc) into test_behaviors.
#include "tests/alloc/alloc_counter.cpp"
