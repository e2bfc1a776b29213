// SHA-256 (FIPS 180-4), for the file header's model hash: compare with `sha256sum FILE`.
#pragma once
#include <cstddef>
#include <cstdint>

namespace hal::log {

class Sha256 {
public:
    Sha256();
    void update(const void* data, std::size_t n);
    void finish(std::uint8_t out[32]);

private:
    void block(const std::uint8_t* p);
    std::uint32_t h_[8];
    std::uint8_t buf_[64];
    std::size_t buf_n_ = 0;
    std::uint64_t total_ = 0;
};

// The hash of a file's bytes; false (out zeroed) when it cannot be read.
bool sha256_file(const char* path, std::uint8_t out[32]);

}  // namespace hal::log
