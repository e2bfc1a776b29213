// Links the project's heap-allocation counter (tests/alloc) into test_vision.
#include "tests/alloc/alloc_counter.cpp"
