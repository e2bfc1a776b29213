// P2OS receive state machine: finds FA FB packets in a byte stream, checks count and checksum,
// and on any failure rescans from the byte after the false header, so a bad or fake packet
// never costs the genuine packet that follows it. A header whose count is still incomplete is
// dropped as soon as a complete valid packet is found inside it, so a corrupted count byte does
// not delay the next SIPs. Fixed buffer, no allocation.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/p2os/codec.hpp"

namespace hal::p2os {

struct RxCounters {
    std::uint64_t bytes_in = 0;
    std::uint64_t packets_ok = 0;
    std::uint64_t bytes_skipped = 0;    // bytes that were not part of any accepted packet
    std::uint64_t bad_count = 0;        // header followed by count < 3 or count > 200
    std::uint64_t bad_checksum = 0;     // complete candidate packet, checksum mismatch
    std::uint64_t preempted = 0;        // incomplete candidate with a valid packet inside it
};

// A packet as delivered: data points into the receiver's buffer and is valid until the next
// feed(). data[0] = command or type byte, n = count - 2 (checksum stripped).
struct PacketView {
    const std::uint8_t* data = nullptr;
    std::size_t n = 0;
};

class Receiver {
public:
    // Feeds bytes; calls sink(const PacketView&) for every valid packet, in stream order.
    template <typename Sink>
    void feed(const std::uint8_t* bytes, std::size_t n, Sink&& sink) {
        counters_.bytes_in += n;
        while (n > 0) {
            const std::size_t room = kCapacity - len_;
            const std::size_t take = n < room ? n : room;
            append(bytes, take);
            bytes += take;
            n -= take;
            PacketView p;
            while (next(p)) sink(p);
            compact();
        }
    }
    // Drops a partial packet (e.g. after the port was reopened); the dropped bytes count as
    // skipped.
    void reset();
    const RxCounters& counters() const { return counters_; }
    std::size_t pending_bytes() const { return len_ - pos_; }

private:
    // Twice the largest packet: after compact() at most kMaxPacket - 1 bytes remain, so each
    // feed round has room for at least one more full packet.
    static constexpr std::size_t kCapacity = 2 * kMaxPacket;
    void append(const std::uint8_t* bytes, std::size_t n);
    bool next(PacketView& out);
    bool valid_at(std::size_t at) const;  // complete packet at buf_[at] has a good checksum
    std::size_t find_complete(std::size_t from) const;  // 0: none
    void compact();

    std::uint8_t buf_[kCapacity] = {};
    std::size_t len_ = 0;
    std::size_t pos_ = 0;  // first byte not yet consumed
    RxCounters counters_;
};

}  // namespace hal::p2os
