// The recorder's engine and the reader: round trip, every single-bit flip caught, torn tails at
// every cut, the ring full counted and never waited for, a slow disk bounded by the drain's
// budget, rotation at record boundaries.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "hal/log/format.hpp"
#include "hal/log/reader.hpp"
#include "hal/log/recorder.hpp"
#include "hal/log/sha256.hpp"
#include "tests/recorder/log_test_util.hpp"

namespace {

using namespace hal::log;
using logtest::MemSink;
using logtest::ScratchDir;

const char kConfig[] = "[loop]\nperiod_us = 58824\n";

FileHeader test_header() {
    FileHeader h{};
    h.period_us = 58824;
    h.frame_every = 3;
    std::snprintf(h.firmware_version, sizeof h.firmware_version, "test");
    h.stage_count = 2;
    std::snprintf(h.stages[0].name, sizeof h.stages[0].name, "capture");
    h.stages[0].budget_us = 5000;
    std::snprintf(h.stages[1].name, sizeof h.stages[1].name, "telemetry");
    h.stages[1].budget_us = 500;
    return h;
}

// The recorder is big (its ring): one, static, re-initialised by each test.
Recorder& recorder() {
    static Recorder r;
    return r;
}

// Settings whose every drain writes (flush_every 1), unless a test says otherwise.
RecorderSettings every_drain() {
    RecorderSettings s;
    s.flush_every = 1;
    return s;
}

bool start(Recorder& r, Sink& sink, hal::Clock& meter, RecorderSettings s = every_drain()) {
    char err[256];
    const bool ok = r.init(s, test_header(), kConfig, sizeof kConfig - 1, sink, meter, err, sizeof err);
    EXPECT_TRUE(ok) << err;
    return ok;
}

struct Appended {
    RecordType type;
    std::vector<std::uint8_t> payload;
};

// A record of the given type with random contents (a frame of w x h).
Appended make_record(std::mt19937& rng, RecordType t, std::uint64_t cycle, int w = 16, int h = 8) {
    Appended a{t, {}};
    std::size_t n = 0;
    if (t == RecordType::cycle) n = sizeof(CycleRecord);
    if (t == RecordType::truth) n = sizeof(TruthRecord);
    if (t == RecordType::frame) n = sizeof(FrameRecord) + static_cast<std::size_t>(w) * h * 3;
    a.payload.resize(n);
    for (auto& b : a.payload) b = static_cast<std::uint8_t>(rng());
    std::memcpy(a.payload.data(), &cycle, sizeof cycle);
    if (t == RecordType::frame) {
        FrameRecord f{};
        f.cycle = cycle;
        f.width = static_cast<std::uint16_t>(w);
        f.height = static_cast<std::uint16_t>(h);
        f.pixel_format = kPixelRgb8;
        std::memcpy(a.payload.data(), &f, sizeof f);
    }
    return a;
}

TEST(Crc32c, MatchesTheStandardCheckValueInHardwareAndTables) {
    EXPECT_EQ(crc32c(0, "123456789", 9), 0xE3069283u);
    EXPECT_EQ(crc32c_portable(0, "123456789", 9), 0xE3069283u);
    EXPECT_EQ(crc32c(crc32c(0, "1234", 4), "56789", 5), 0xE3069283u);
    EXPECT_EQ(crc32c(0, "", 0), 0u);
    // Every length and alignment agrees between the two paths.
    std::mt19937 rng(9);
    std::vector<std::uint8_t> b(300);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    for (std::size_t off = 0; off < 9; ++off)
        for (std::size_t n = 0; off + n <= b.size(); n += 7)
            ASSERT_EQ(crc32c(0, b.data() + off, n), crc32c_portable(0, b.data() + off, n)) << off << " " << n;
    std::printf("crc32c: %s\n", crc32c_hardware() ? "CPU instructions" : "tables");
}

TEST(Sha256, MatchesFips180Vectors) {
    auto hex = [](const char* s) {
        Sha256 h;
        h.update(s, std::strlen(s));
        std::uint8_t d[32];
        h.finish(d);
        char out[65];
        for (int i = 0; i < 32; ++i) std::snprintf(out + 2 * i, 3, "%02x", d[i]);
        return std::string(out);
    };
    EXPECT_EQ(hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Recorder, RoundTripThroughFilesIsIdentical) {
    ScratchDir dir;
    DirSink sink;
    char err[256];
    ASSERT_TRUE(sink.init(dir.path().c_str(), "rt", err, sizeof err)) << err;
    hal::SimClock meter;
    Recorder& r = recorder();
    ASSERT_TRUE(start(r, sink, meter));
    std::mt19937 rng(7);
    std::vector<Appended> sent;
    for (std::uint64_t c = 0; c < 400; ++c) {
        r.set_cycle(c);
        std::vector<Appended> now{make_record(rng, RecordType::cycle, c)};
        if (c % 3 == 0) now.push_back(make_record(rng, RecordType::frame, c, 160, 120));
        if (c % 2 == 0) now.push_back(make_record(rng, RecordType::truth, c));
        for (const Appended& a : now) {
            ASSERT_TRUE(r.append(a.type, a.payload.data(), a.payload.size()));
            sent.push_back(a);
        }
        r.drain(1000000);
    }
    r.close(400, 1000000);
    EXPECT_EQ(r.counts().dropped_records, 0u);

    const auto files = dir.files();
    ASSERT_EQ(files.size(), 1u);
    const logtest::ReadBack back = logtest::read_all(files[0]);
    ASSERT_TRUE(back.opened);
    EXPECT_TRUE(back.damage.empty());
    ASSERT_EQ(back.records.size(), sent.size() + 2);  // + file header + end record
    EXPECT_EQ(back.records.front().type, RecordType::file_header);
    for (std::size_t i = 0; i < sent.size(); ++i) {
        EXPECT_EQ(back.records[i + 1].type, sent[i].type) << i;
        EXPECT_EQ(back.records[i + 1].payload, sent[i].payload) << i;
    }
    EndRecord e{};
    ASSERT_EQ(back.records.back().type, RecordType::end);
    std::memcpy(&e, back.records.back().payload.data(), sizeof e);
    EXPECT_EQ(e.reason, kEndClosed);
    EXPECT_EQ(e.records, sent.size());
    EXPECT_EQ(e.cycles, 400u);

    Reader rd;
    ASSERT_TRUE(rd.open(files[0].c_str()));
    ASSERT_EQ(rd.next(), ReadStatus::ok);
    FileHeader fh{};
    const char* text = nullptr;
    std::uint32_t n = 0;
    ASSERT_TRUE(parse_file_header(rd, fh, &text, &n));
    EXPECT_EQ(std::string(text, n), kConfig);
    EXPECT_STREQ(fh.stages[1].name, "telemetry");
    EXPECT_EQ(fh.file_index, 0u);
}

// A small log of every record type, as bytes.
std::vector<std::uint8_t> small_log(std::vector<std::uint64_t>& offsets) {
    MemSink sink;
    hal::SimClock meter;
    Recorder& r = recorder();
    if (!start(r, sink, meter)) return {};
    std::mt19937 rng(3);
    for (RecordType t : {RecordType::cycle, RecordType::frame, RecordType::truth}) {
        const Appended a = make_record(rng, t, 5);
        r.append(a.type, a.payload.data(), a.payload.size());
    }
    r.close(6, 1000000);
    std::vector<std::uint8_t> bytes = sink.files.at(0);
    offsets.clear();
    for (std::size_t at = 0; at + sizeof(RecordHeader) <= bytes.size();) {
        offsets.push_back(at);
        RecordHeader h;
        std::memcpy(&h, bytes.data() + at, sizeof h);
        at += sizeof h + h.length;
    }
    return bytes;
}

TEST(Reader, CrcCatchesEverySingleBitFlip) {
    std::vector<std::uint64_t> offsets;
    std::vector<std::uint8_t> bytes = small_log(offsets);
    ASSERT_EQ(offsets.size(), 5u);  // header, cycle, frame, truth, end
    ScratchDir dir;
    const std::string path = dir.path() + "/flip.log";
    ASSERT_TRUE(logtest::write_file(path, bytes));
    ASSERT_EQ(logtest::read_all(path).records.size(), 5u);
    std::FILE* f = std::fopen(path.c_str(), "r+b");
    ASSERT_NE(f, nullptr);
    std::size_t flips = 0, failures = 0;
    Reader reader;  // one, reused: the loop is long under the sanitizers
    for (std::size_t byte = 0; byte < bytes.size(); ++byte) {
        const std::uint64_t rec = *(std::upper_bound(offsets.begin(), offsets.end(), byte) - 1);
        for (int bit = 0; bit < 8; ++bit) {
            const std::uint8_t flipped = static_cast<std::uint8_t>(bytes[byte] ^ (1u << bit));
            std::fseek(f, static_cast<long>(byte), SEEK_SET);
            std::fputc(flipped, f);
            std::fflush(f);
            const logtest::ReadBack b = logtest::read_all(path, reader);
            ++flips;
            // The flipped record, and only it, is lost; the damage is reported where it starts.
            const bool ok = b.records.size() == 4 && !b.damage.empty() && b.damage[0] == rec;
            if (!ok && ++failures <= 5)
                ADD_FAILURE() << "flip of bit " << bit << " of byte " << byte << " (record at " << rec << "): "
                              << b.records.size() << " records, " << b.damage.size() << " damage";
            std::fseek(f, static_cast<long>(byte), SEEK_SET);
            std::fputc(bytes[byte], f);
        }
    }
    std::fclose(f);
    EXPECT_EQ(flips, bytes.size() * 8);
    EXPECT_EQ(failures, 0u);
}

TEST(Reader, TornTailAtEveryCutIsReportedAndEverythingBeforeItReads) {
    std::vector<std::uint64_t> offsets;
    std::vector<std::uint8_t> bytes = small_log(offsets);
    ASSERT_EQ(offsets.size(), 5u);
    ScratchDir dir;
    const std::string path = dir.path() + "/torn.log";
    // Cut inside the frame record (the third): header and cycle record survive.
    for (std::uint64_t cut = offsets[2] + 1; cut < offsets[3]; cut += 7) {
        ASSERT_TRUE(logtest::write_file(path, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(cut))));
        Reader r;
        ASSERT_TRUE(r.open(path.c_str()));
        EXPECT_EQ(r.next(), ReadStatus::ok);
        EXPECT_EQ(r.next(), ReadStatus::ok);
        EXPECT_EQ(r.type(), RecordType::cycle);
        EXPECT_EQ(r.next(), ReadStatus::torn) << cut;
        EXPECT_EQ(r.offset(), offsets[2]);
        char msg[400];
        EXPECT_NE(std::string(r.describe(ReadStatus::torn, msg, sizeof msg)).find("byte " + std::to_string(offsets[2])),
                  std::string::npos)
            << msg;
        EXPECT_FALSE(r.resync());  // nothing intact after a torn tail
    }
    // The whole file reads to its end.
    ASSERT_TRUE(logtest::write_file(path, bytes));
    Reader r;
    ASSERT_TRUE(r.open(path.c_str()));
    for (int i = 0; i < 5; ++i) EXPECT_EQ(r.next(), ReadStatus::ok);
    EXPECT_EQ(r.next(), ReadStatus::end);
}

TEST(Reader, GarbageBeforeAndBetweenRecordsIsSkippedByResync) {
    std::vector<std::uint64_t> offsets;
    std::vector<std::uint8_t> bytes = small_log(offsets);
    std::vector<std::uint8_t> damaged(bytes.begin(), bytes.begin() + static_cast<long>(offsets[2]));
    for (int i = 0; i < 333; ++i) damaged.push_back(static_cast<std::uint8_t>(i * 13));
    damaged.insert(damaged.end(), bytes.begin() + static_cast<long>(offsets[2]), bytes.end());
    ScratchDir dir;
    const std::string path = dir.path() + "/junk.log";
    ASSERT_TRUE(logtest::write_file(path, damaged));
    const logtest::ReadBack b = logtest::read_all(path);
    EXPECT_EQ(b.records.size(), 5u);
    ASSERT_EQ(b.damage.size(), 1u);
    EXPECT_EQ(b.damage[0], offsets[2]);
    EXPECT_EQ(b.damage_kind[0], ReadStatus::bad_magic);
}

TEST(Recorder, RingFullIsCountedAndTheStageNeverWaits) {
    MemSink sink;
    sink.block = true;  // the disk takes nothing
    hal::SimClock meter;
    Recorder& r = recorder();
    RecorderSettings s = every_drain();
    s.ring_bytes = 64 << 10;
    ASSERT_TRUE(start(r, sink, meter, s));
    std::mt19937 rng(1);
    const std::size_t rec = sizeof(RecordHeader) + sizeof(CycleRecord);
    const std::size_t fit = s.ring_bytes / rec;
    int accepted = 0;
    for (std::uint64_t c = 0; c < 200; ++c) {
        const Appended a = make_record(rng, RecordType::cycle, c);
        accepted += r.append(a.type, a.payload.data(), a.payload.size());
        const int calls = sink.calls;
        r.drain(1000000);
        EXPECT_EQ(sink.calls, calls + 1);  // one attempt, EAGAIN, back to the loop
    }
    EXPECT_EQ(static_cast<std::size_t>(accepted), fit);
    EXPECT_EQ(r.counts().records, fit);
    EXPECT_EQ(r.counts().dropped_records, 200 - fit);
    EXPECT_EQ(r.counts().dropped_bytes, (200 - fit) * rec);
    EXPECT_EQ(r.counts().would_block, 200u);
    EXPECT_EQ(r.counts().ring_high_water, fit * rec);
    // The disk comes back: what the ring held goes out whole, the dropped ones are a gap.
    sink.block = false;
    r.drain(1000000);
    EXPECT_EQ(r.used(), 0u);
    r.close(200, 1000000);
    ScratchDir dir;
    ASSERT_TRUE(logtest::write_file(dir.path() + "/full.log", sink.files.at(0)));
    const logtest::ReadBack b = logtest::read_all(dir.path() + "/full.log");
    EXPECT_TRUE(b.damage.empty());
    ASSERT_EQ(b.records.size(), fit + 2);
    std::uint64_t last = 0;
    std::memcpy(&last, b.records[fit].payload.data(), 8);
    EXPECT_EQ(last, fit - 1);
    EndRecord e{};
    std::memcpy(&e, b.records.back().payload.data(), sizeof e);
    EXPECT_EQ(e.dropped_records, 200 - fit);
}

TEST(Recorder, SlowDiskIsBoundedByTheDrainBudget) {
    MemSink sink;
    hal::SimClock meter;
    sink.meter = &meter;
    sink.cost_us = 1000;          // every write takes 1 ms
    sink.accept_per_call = 4096;  // and takes 4 KiB
    Recorder& r = recorder();
    RecorderSettings s = every_drain();
    s.ring_bytes = 256 << 10;
    ASSERT_TRUE(start(r, sink, meter, s));
    std::mt19937 rng(2);
    for (std::uint64_t c = 0; c < 100; ++c) {
        const Appended a = make_record(rng, RecordType::frame, c, 160, 120);
        r.append(a.type, a.payload.data(), a.payload.size());
        const hal::Micros t0 = meter.now_us();
        r.drain(300);
        EXPECT_LE(meter.now_us() - t0, 1000);  // one write, then the budget says stop
    }
    EXPECT_GT(r.counts().dropped_records, 50u);
    EXPECT_GT(r.counts().budget_stops, 50u);
    r.close(100, 100000000);
    ScratchDir dir;
    ASSERT_TRUE(logtest::write_file(dir.path() + "/slow.log", sink.files.at(0)));
    const logtest::ReadBack b = logtest::read_all(dir.path() + "/slow.log");
    EXPECT_TRUE(b.damage.empty());
    EXPECT_EQ(b.records.size(), r.counts().records + 2);
}

TEST(Recorder, DrainWritesAtMostDrainBytes) {
    MemSink sink;
    hal::SimClock meter;
    Recorder& r = recorder();
    RecorderSettings s = every_drain();
    s.drain_bytes = 5000;
    ASSERT_TRUE(start(r, sink, meter, s));
    std::mt19937 rng(4);
    const Appended a = make_record(rng, RecordType::frame, 0, 160, 120);
    r.append(a.type, a.payload.data(), a.payload.size());
    std::size_t before = 0;
    while (r.used() > 0) {
        r.drain(1000000);
        EXPECT_LE(sink.files.at(0).size() - before, 5000u);
        before = sink.files.at(0).size();
    }
}

TEST(Recorder, RotatesBySizeAtRecordBoundariesEachFileWithItsHeader) {
    MemSink sink;
    hal::SimClock meter;
    Recorder& r = recorder();
    RecorderSettings s = every_drain();
    s.file_bytes = 150 << 10;
    ASSERT_TRUE(start(r, sink, meter, s));
    std::mt19937 rng(5);
    std::vector<Appended> sent;
    for (std::uint64_t c = 0; c < 60; ++c) {
        r.set_cycle(c);
        sent.push_back(make_record(rng, RecordType::cycle, c));
        sent.push_back(make_record(rng, RecordType::frame, c, 160, 120));
        ASSERT_TRUE(r.append(sent[sent.size() - 2].type, sent[sent.size() - 2].payload.data(), sent[sent.size() - 2].payload.size()));
        ASSERT_TRUE(r.append(sent.back().type, sent.back().payload.data(), sent.back().payload.size()));
        r.drain(1000000);
    }
    r.close(60, 1000000);
    ASSERT_GE(sink.files.size(), 20u);  // two frames a file
    EXPECT_EQ(r.counts().files, sink.files.size());
    ScratchDir dir;
    std::size_t k = 0;
    for (std::size_t i = 0; i < sink.files.size(); ++i) {
        EXPECT_LE(sink.files[i].size(), s.file_bytes);
        const std::string path = dir.path() + "/part" + std::to_string(i) + ".log";
        ASSERT_TRUE(logtest::write_file(path, sink.files[i]));
        const logtest::ReadBack b = logtest::read_all(path);
        EXPECT_TRUE(b.damage.empty());
        ASSERT_GE(b.records.size(), 3u);
        ASSERT_EQ(b.records.front().type, RecordType::file_header);
        FileHeader fh{};
        std::memcpy(&fh, b.records.front().payload.data(), sizeof fh);
        EXPECT_EQ(fh.file_index, i);
        std::uint64_t first_cycle = 0;
        std::memcpy(&first_cycle, b.records[1].payload.data(), 8);
        EXPECT_EQ(fh.first_cycle, first_cycle);
        ASSERT_EQ(b.records.back().type, RecordType::end);
        EndRecord e{};
        std::memcpy(&e, b.records.back().payload.data(), sizeof e);
        EXPECT_EQ(e.reason, i + 1 < sink.files.size() ? kEndRotated : kEndClosed);
        EXPECT_EQ(e.records, b.records.size() - 2);
        for (std::size_t j = 1; j + 1 < b.records.size(); ++j, ++k) {
            ASSERT_LT(k, sent.size());
            EXPECT_EQ(b.records[j].payload, sent[k].payload);
        }
    }
    EXPECT_EQ(k, sent.size());
}

TEST(Recorder, FlushEveryBatchesTheWrites) {
    MemSink sink;
    hal::SimClock meter;
    Recorder& r = recorder();
    RecorderSettings s;
    s.flush_every = 4;
    s.flush_bytes = 20000;
    ASSERT_TRUE(start(r, sink, meter, s));
    std::mt19937 rng(6);
    for (std::uint64_t c = 0; c < 40; ++c) {
        const Appended a = make_record(rng, RecordType::cycle, c);
        r.append(a.type, a.payload.data(), a.payload.size());
        r.drain(1000000);
        EXPECT_EQ(r.used(), (c + 1) % 4 == 0 ? 0u : ((c + 1) % 4) * (sizeof(RecordHeader) + sizeof(CycleRecord))) << c;
    }
    EXPECT_EQ(sink.calls, 11);  // every 4th drain: the file header and the ring the first time, then the ring
    // flush_bytes waiting go out at once.
    const Appended f = make_record(rng, RecordType::frame, 40, 64, 64);  // 12 KiB
    r.append(f.type, f.payload.data(), f.payload.size());
    r.drain(1000000);
    EXPECT_GT(r.used(), 0u);
    r.append(f.type, f.payload.data(), f.payload.size());
    r.drain(1000000);
    EXPECT_EQ(r.used(), 0u);
}

TEST(Recorder, RefusesSettingsItCannotHonour) {
    MemSink sink;
    hal::SimClock meter;
    Recorder& r = recorder();
    char err[256];
    RecorderSettings s = every_drain();
    s.ring_bytes = Recorder::kRingCapacity + 1;
    EXPECT_FALSE(r.init(s, test_header(), kConfig, 10, sink, meter, err, sizeof err));
    EXPECT_NE(std::string(err).find("ring"), std::string::npos);
    s = RecorderSettings{};
    s.file_bytes = 1000;
    EXPECT_FALSE(r.init(s, test_header(), kConfig, 10, sink, meter, err, sizeof err));
    EXPECT_NE(std::string(err).find("file_bytes"), std::string::npos);
    std::vector<char> big(Recorder::kStageCapacity, 'x');
    EXPECT_FALSE(r.init(RecorderSettings{}, test_header(), big.data(), big.size(), sink, meter, err, sizeof err));
    EXPECT_NE(std::string(err).find("configuration"), std::string::npos);
}

}  // namespace
