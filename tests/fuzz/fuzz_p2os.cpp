// libFuzzer target for the P2OS receive path: arbitrary bytes through the Receiver (in chunks
// the input chooses) and every packet it yields through the SIP and identity parsers, checking
// the receiver's invariants. Built by `make fuzz` with clang -fsanitize=fuzzer,address,undefined
// (the entry point only exists with -DP2OS_FUZZ_MAIN, so the g++ test build ignores this file).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/receiver.hpp"
#include "hal/p2os/sip.hpp"

namespace {
void check(bool ok) {
    if (!ok) std::abort();
}

void use_packet(const hal::p2os::PacketView& p, std::uint64_t& packet_bytes,
                hal::p2os::OdometryUnwrapper& odo) {
    using namespace hal::p2os;
    check(p.n >= 1 && p.n <= kMaxCount - 2);
    packet_bytes += p.n + 5;
    // What the receiver accepted must carry a correct checksum right after the body.
    const std::uint16_t c = checksum(p.data, p.n);
    check(p.data[p.n] == (c >> 8) && p.data[p.n + 1] == (c & 0xFF));
    Sip s;
    if (parse_sip(p.data, p.n, s) == SipStatus::ok) {
        check(s.sonar_count <= kMaxSonars);
        check(s.xpos <= 0x7FFF && s.ypos <= 0x7FFF);
        odo.update(s.xpos, s.ypos, 0.84);
        const double th = theta_rad(s.theta, 0.001534);
        check(th > -3.1416 && th <= 3.1416);
    }
    RobotIdentity id;
    if (parse_identity(p.data, p.n, id)) check(id.name[sizeof id.name - 1] == 0);
    std::int32_t v = 0;
    if (p.n >= 1 && decode_int_arg(p.data + 1, p.n - 1, v) == ArgStatus::ok) {
        check(v >= -65535 && v <= 65535);
        std::int32_t l = 0, r = 0;
        decode_vel2(v, l, r);
        check(l >= -128 && l <= 127 && r >= -128 && r <= 127);
    }
}
}  // namespace

// One fuzz input; also callable from ordinary tests.
extern "C" int p2os_fuzz_one(const std::uint8_t* data, std::size_t size) {
    using namespace hal::p2os;
    if (size == 0) return 0;
    const std::size_t chunk = 1 + data[0] % 64;
    ++data;
    --size;
    Receiver rx;
    OdometryUnwrapper odo;
    std::uint64_t packet_bytes = 0;
    for (std::size_t i = 0; i < size; i += chunk) {
        const std::size_t n = size - i < chunk ? size - i : chunk;
        rx.feed(data + i, n, [&](const PacketView& p) { use_packet(p, packet_bytes, odo); });
    }
    const RxCounters& c = rx.counters();
    check(c.bytes_in == size);
    check(c.bytes_skipped + packet_bytes + rx.pending_bytes() == size);
    check(rx.pending_bytes() < kMaxPacket);
    // The SIP parser straight on the raw bytes, of any length.
    Sip s;
    (void)parse_sip(data, size < kMaxCount ? size : kMaxCount, s);
    return 0;
}

#ifdef P2OS_FUZZ_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return p2os_fuzz_one(data, size);
}
#endif
