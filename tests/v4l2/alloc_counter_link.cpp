// Links the project's heap-allocation counter (tests/alloc) into test_v4l2 for the grabber's
// no-allocation-after-open test.
#include "tests/alloc/alloc_counter.cpp"
