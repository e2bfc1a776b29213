// Links the project's heap-allocation counter (tests/alloc) into test_hil for the no-allocation
// test of the serial modes.
#include "tests/alloc/alloc_counter.cpp"
