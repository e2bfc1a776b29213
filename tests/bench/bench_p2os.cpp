// P2OS receive throughput (clean and garbage-laden SIP streams), SIP parse and command encode
// cost; the peer is a plain byte-at-a-time header/count/checksum state machine of the kind
// ARIA uses (no rescan), in the same run, as a ratio. Ends with `bench:` lines (medians).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/receiver.hpp"
#include "hal/p2os/sip.hpp"

using namespace hal::p2os;

namespace {
std::vector<std::uint8_t> make_stream(bool garbage, int sonars) {
    std::mt19937 rng(7);
    std::vector<std::uint8_t> s;
    for (int i = 0; s.size() < (1u << 20); ++i) {
        Sip sip;
        sip.type = kSipMoving;
        sip.xpos = static_cast<std::uint16_t>(i * 13 & 0x7FFF);
        sip.theta = static_cast<std::int16_t>(i % 2048);
        sip.sonar_count = static_cast<std::uint8_t>(sonars);
        for (int k = 0; k < sonars; ++k) sip.sonar_range[k] = static_cast<std::uint16_t>(rng() % 20000);
        std::uint8_t body[kMaxCount], pkt[kMaxPacket];
        const std::size_t n = frame(pkt, sizeof pkt, body, encode_sip_body(sip, body, sizeof body));
        s.insert(s.end(), pkt, pkt + n);
        if (garbage && i % 4 == 0)
            for (int k = 0; k < 12; ++k) s.push_back(k % 3 == 0 ? 0xFA : static_cast<std::uint8_t>(rng()));
    }
    return s;
}

// Peer: the classic receiver: hunt FA, FB, read count, collect, verify, start over.
struct BytewiseReceiver {
    enum { kSync1, kSync2, kCount, kData } st = kSync1;
    std::uint8_t buf[kMaxPacket];
    std::size_t have = 0, need = 0;
    std::uint64_t ok = 0;
    void feed(const std::uint8_t* p, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint8_t b = p[i];
            switch (st) {
                case kSync1: if (b == kHeader0) st = kSync2; break;
                case kSync2: st = b == kHeader1 ? kCount : kSync1; break;
                case kCount:
                    if (b < kMinCount || b > kMaxCount) { st = kSync1; break; }
                    need = b;
                    have = 0;
                    st = kData;
                    break;
                case kData:
                    buf[have++] = b;
                    if (have == need) {
                        const std::uint16_t c = checksum(buf, need - 2);
                        if (buf[need - 2] == (c >> 8) && buf[need - 1] == (c & 0xFF)) ++ok;
                        st = kSync1;
                    }
                    break;
            }
        }
    }
};

constexpr std::size_t kChunk = 256;  // what one read() of the port returns at most

void BM_Rx(benchmark::State& state) {
    const auto s = make_stream(state.range(0) != 0, static_cast<int>(state.range(1)));
    std::uint64_t packets = 0;
    for (auto _ : state) {
        Receiver rx;
        for (std::size_t i = 0; i < s.size(); i += kChunk)
            rx.feed(s.data() + i, std::min(kChunk, s.size() - i),
                    [&](const PacketView& p) { benchmark::DoNotOptimize(p.data); ++packets; });
    }
    benchmark::DoNotOptimize(packets);
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.size()));
}

void BM_RxPeer(benchmark::State& state) {
    const auto s = make_stream(state.range(0) != 0, static_cast<int>(state.range(1)));
    for (auto _ : state) {
        BytewiseReceiver rx;
        for (std::size_t i = 0; i < s.size(); i += kChunk)
            rx.feed(s.data() + i, std::min(kChunk, s.size() - i));
        benchmark::DoNotOptimize(rx.ok);
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.size()));
}

void BM_SipParse(benchmark::State& state) {
    Sip sip;
    sip.type = kSipMoving;
    sip.sonar_count = 16;
    std::uint8_t body[kMaxCount];
    const std::size_t n = encode_sip_body(sip, body, sizeof body);
    Sip out;
    for (auto _ : state) {
        benchmark::DoNotOptimize(parse_sip(body, n, out));
        benchmark::ClobberMemory();
    }
}

void BM_EncodeVelRvel(benchmark::State& state) {
    std::uint8_t b[32];
    std::int32_t v = 0;
    for (auto _ : state) {
        std::size_t n = encode_int(b, sizeof b, kVel, (v++ % 1500) - 750);
        n += encode_int(b + n, sizeof b - n, kRVel, (v % 200) - 100);
        benchmark::DoNotOptimize(n);
        benchmark::ClobberMemory();
    }
}

// Collects the medians for the summary lines.
class Collector : public benchmark::ConsoleReporter {
public:
    // No colour codes, so the summary lines start at the beginning of a line.
    Collector() : benchmark::ConsoleReporter(OO_Tabular) {}
    std::map<std::string, benchmark::BenchmarkReporter::Run> median;
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs)
            if (r.aggregate_name == "median") median[r.run_name.function_name + "/" + r.run_name.args] = r;
        ConsoleReporter::ReportRuns(runs);
    }
};

double mb_s(const benchmark::BenchmarkReporter::Run& r) {
    const auto it = r.counters.find("bytes_per_second");
    return it == r.counters.end() ? 0.0 : it->second.value / 1e6;
}
}  // namespace

// args: {garbage 0/1, sonars per SIP}
BENCHMARK(BM_Rx)->Args({0, 0})->Args({1, 0})->Args({0, 16})->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_RxPeer)->Args({0, 0})->Args({1, 0})->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_SipParse)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_EncodeVelRvel)->Repetitions(5)->ReportAggregatesOnly(true);

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    Collector rep;
    benchmark::RunSpecifiedBenchmarks(&rep);
    auto get = [&](const char* k) { return rep.median.count(k) ? rep.median[k] : benchmark::BenchmarkReporter::Run{}; };
    const double clean = mb_s(get("BM_Rx/0/0")), dirty = mb_s(get("BM_Rx/1/0"));
    const double sonar = mb_s(get("BM_Rx/0/16"));
    const double peer_clean = mb_s(get("BM_RxPeer/0/0")), peer_dirty = mb_s(get("BM_RxPeer/1/0"));
    std::printf("bench: p2os.rx_throughput %.1f MB/s\n", clean);
    std::printf("bench: p2os.rx_throughput_garbage %.1f MB/s\n", dirty);
    std::printf("bench: p2os.rx_throughput_sonar16 %.1f MB/s\n", sonar);
    std::printf("bench: p2os.rx_peer_bytewise %.1f MB/s\n", peer_clean);
    std::printf("bench: p2os.rx_ratio_vs_bytewise %.2f x\n", peer_clean > 0 ? clean / peer_clean : 0);
    std::printf("bench: p2os.rx_ratio_vs_bytewise_garbage %.2f x\n", peer_dirty > 0 ? dirty / peer_dirty : 0);
    std::printf("bench: p2os.rx_vs_115200_baud %.0f x\n", clean * 1e6 / 11520.0);
    std::printf("bench: p2os.sip_parse %.1f ns\n", get("BM_SipParse/").GetAdjustedRealTime());
    std::printf("bench: p2os.encode_vel_rvel %.1f ns\n", get("BM_EncodeVelRvel/").GetAdjustedRealTime());
    benchmark::Shutdown();
    return 0;
}
