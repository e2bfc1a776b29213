// The one way start-up reads an input file (the config, the avoid model): whole, bounded, and
// only when it is a regular file. Used by firmware/ and behaviors/; knows nothing of either.
#pragma once
#include <cstddef>
#include <string>

namespace util {

// Reads a whole regular file of at most max_bytes into out. Directories, devices, FIFOs and
// sockets are refused by name without being read (a FIFO never blocks the open); so is a file
// over max_bytes, or one that grows past it while read. error = "PATH: message".
bool read_regular_file(const char* path, std::size_t max_bytes, std::string& out, std::string& error);

}  // namespace util
