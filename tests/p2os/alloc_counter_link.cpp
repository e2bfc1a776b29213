// Links the project's heap-allocation counter (tests/alloc) into test_p2os for the no-allocation
// test of the driver and the emulator.
#include "tests/alloc/alloc_counter.cpp"
