// P2OS receive state machine (see receiver.hpp).
#include "hal/p2os/receiver.hpp"

#include <cstring>

namespace hal::p2os {

void Receiver::append(const std::uint8_t* bytes, std::size_t n) {
    std::memcpy(buf_ + len_, bytes, n);
    len_ += n;
}

void Receiver::reset() {
    counters_.bytes_skipped += len_ - pos_;
    len_ = pos_ = 0;
}

bool Receiver::valid_at(std::size_t at) const {
    const std::size_t count = buf_[at + 2];
    const std::uint8_t* body = buf_ + at + 3;
    const std::size_t n = count - 2;
    return checksum(body, n) == static_cast<std::uint16_t>(body[n] << 8 | body[n + 1]);
}

std::size_t Receiver::find_complete(std::size_t from) const {
    for (std::size_t q = from; q + 3 <= len_; ++q) {
        if (buf_[q] != kHeader0 || buf_[q + 1] != kHeader1) continue;
        const std::size_t count = buf_[q + 2];
        if (count < kMinCount || count > kMaxCount || q + 3 + count > len_) continue;
        if (valid_at(q)) return q;
    }
    return 0;
}

bool Receiver::next(PacketView& out) {
    while (pos_ < len_) {
        if (buf_[pos_] != kHeader0) {
            ++pos_;
            ++counters_.bytes_skipped;
            continue;
        }
        if (len_ - pos_ < 3) return false;  // need header + count to judge
        if (buf_[pos_ + 1] != kHeader1) {
            ++pos_;
            ++counters_.bytes_skipped;
            continue;
        }
        const std::size_t count = buf_[pos_ + 2];  // unsigned: counts up to 200 are legal
        if (count < kMinCount || count > kMaxCount) {
            ++counters_.bad_count;
            ++pos_;  // rescan from the byte after the false header's first byte
            ++counters_.bytes_skipped;
            continue;
        }
        if (len_ - pos_ < count + 3) {
            // Incomplete. If a complete valid packet already sits inside it, this header was
            // false (a corrupted count would otherwise hold up to 200 bytes of genuine SIPs).
            const std::size_t q = find_complete(pos_ + 1);
            if (q == 0) return false;
            ++counters_.preempted;
            counters_.bytes_skipped += q - pos_;
            pos_ = q;
            continue;
        }
        if (!valid_at(pos_)) {
            ++counters_.bad_checksum;
            ++pos_;
            ++counters_.bytes_skipped;
            continue;
        }
        out.data = buf_ + pos_ + 3;
        out.n = count - 2;
        pos_ += count + 3;
        ++counters_.packets_ok;
        return true;
    }
    return false;
}

void Receiver::compact() {
    if (pos_ == 0) return;
    std::memmove(buf_, buf_ + pos_, len_ - pos_);
    len_ -= pos_;
    pos_ = 0;
}

}  // namespace hal::p2os
