// The flight recorder's engine, onboard: stages append whole records (header and CRC made here)
// into a fixed byte ring; the telemetry stage drains the ring into a sink within a time and byte
// budget, with non-blocking writes where the system has them. A record that does not fit the ring
// is dropped and counted, never waited for. Files rotate by size at record boundaries, each new
// file starting with its own file header. No allocation anywhere: the ring and the staging
// buffer are members of compile-time size.
#pragma once
#include <sys/uio.h>

#include <cstddef>
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/log/format.hpp"

namespace hal::log {

// Where the bytes go: DirSink's files, or a test's slow / stuck / failing stand-in.
class Sink {
public:
    virtual ~Sink() = default;
    // Starts file number index (0, 1, ...); false with a message.
    virtual bool open_file(std::uint32_t index, char* error, std::size_t n) = 0;
    // Writes a prefix of v[0..cnt): bytes written, or -1 with errno (EAGAIN: would block).
    // nowait: fail with EAGAIN rather than wait for the disk, where the system can tell.
    virtual long write(const iovec* v, int cnt, bool nowait) = 0;
    virtual void close_file() = 0;
};

// Files DIR/PREFIX-NNN.log (NNN the rotation index), created new, never overwritten.
class DirSink final : public Sink {
public:
    // Creates dir if missing (one level). prefix e.g. "soccer-20261219-195222"; when its first
    // file exists already, "_2", "_3"... is added. false with a message.
    bool init(const char* dir, const char* prefix, char* error, std::size_t n);
    bool open_file(std::uint32_t index, char* error, std::size_t n) override;
    long write(const iovec* v, int cnt, bool nowait) override;
    void close_file() override;
    ~DirSink() override { close_file(); }
    const char* path() const { return path_; }  // the file being written ("" before the first)
    bool nowait() const { return nowait_; }     // pwritev2(RWF_NOWAIT) is in use

private:
    void make_path(std::uint32_t index, char* out, std::size_t n) const;
    char dir_[256] = {};
    char prefix_[96] = {};
    char path_[384] = {};
    int fd_ = -1;
    bool nowait_ = true;  // until the kernel says it cannot (EOPNOTSUPP): then plain writev()
};

struct RecorderSettings {
    std::size_t ring_bytes = 4u << 20;      // <= Recorder::kRingCapacity
    std::uint64_t file_bytes = 64u << 20;   // rotate before a file would grow beyond this
    std::size_t drain_bytes = 256u << 10;   // most bytes one drain() writes
    // A drain writes only when flush_every drains have passed since the last write, or
    // flush_bytes are waiting: a write costs a few microseconds plus ~1 ns a byte, so records go
    // out in batches. What a kill -9 can lose is what waits in the ring: at most flush_every
    // cycles' records (or flush_bytes).
    int flush_every = 17;
    std::size_t flush_bytes = 32u << 10;
};

struct RecorderCounts {
    std::uint64_t records = 0;          // appended to the ring
    std::uint64_t dropped_records = 0;  // did not fit the ring
    std::uint64_t dropped_bytes = 0;
    std::uint64_t bytes_written = 0;    // into the sink, file headers included
    std::uint64_t writes = 0;           // write calls that wrote something
    std::uint64_t would_block = 0;      // writes the sink refused with EAGAIN
    std::uint64_t forced_writes = 0;    // blocking writes after a long run of would_block
    std::uint64_t write_errors = 0;     // other write failures (the recorder then stops)
    std::uint64_t budget_stops = 0;     // drains ended by the time budget with bytes left
    std::uint32_t files = 0;            // files opened
    std::size_t ring_high_water = 0;
};

class Recorder {
public:
    static constexpr std::size_t kRingCapacity = 4u << 20;
    static constexpr std::size_t kStageCapacity = 64u << 10;  // file header + configuration text
    static constexpr std::size_t kMaxMarks = 256;             // file ends waiting in the ring

    // header: the file header's fixed part (magic, versions, stage table...); file_index,
    // first_cycle and config_length are filled here. config: the configuration text (copied).
    // Opens the first file and stages its header. false with a message.
    bool init(const RecorderSettings& s, const FileHeader& header, const char* config, std::size_t config_n,
              Sink& sink, Clock& meter, char* error, std::size_t n);
    bool active() const { return active_; }

    // The cycle the next records belong to (the next file's first_cycle).
    void set_cycle(std::uint64_t cycle) { cycle_ = cycle; }
    // Whether a record of payload n bytes fits the ring now (with `also` more bytes after it).
    bool fits(std::size_t n, std::size_t also = 0) const;
    // One record of payload a (+ b): false when it does not fit (counted as dropped).
    bool append(RecordType type, const void* a, std::size_t na, const void* b = nullptr, std::size_t nb = 0);
    // When a write is due (see flush_every): writes waiting bytes until the ring is empty,
    // drain_bytes are written, the sink would block, or budget_us has passed on the meter
    // clock (checked before each write; the first write always goes).
    void drain(Micros budget_us);
    // A record the caller could not even offer (it knew it would not fit): counted as dropped.
    void count_dropped(std::size_t payload) {
        ++counts_.dropped_records;
        counts_.dropped_bytes += sizeof(RecordHeader) + payload;
    }
    // Drains everything (up to timeout_us on the meter), writes the end record, closes the file.
    void close(std::uint64_t cycles, Micros timeout_us);

    const RecorderCounts& counts() const { return counts_; }
    const char* error() const { return error_; }  // why the recorder stopped (write error)
    std::size_t used() const { return static_cast<std::size_t>(tail_ - head_); }
    std::size_t ring_bytes() const { return ring_size_; }

private:
    struct Mark {
        std::uint64_t at;           // ring byte (absolute) where the file ends
        std::uint64_t records;      // records in that file
        std::uint64_t next_cycle;   // the next file's first cycle
    };
    void copy_in(const void* p, std::size_t n);
    void stage_header(std::uint64_t first_cycle);
    void stage_end(std::uint32_t reason, std::uint64_t records, std::uint64_t cycles);
    // One write of the staged bytes or of ring bytes (up to limit): bytes written, 0 when the
    // sink would block, -1 on an error (the recorder stops).
    long write_some(std::size_t limit, bool nowait);
    bool pending() const { return stage_ || head_ < tail_ || mark_n_ > 0; }
    void fail(const char* what, int err);

    Sink* sink_ = nullptr;
    Clock* meter_ = nullptr;
    RecorderSettings set_;
    bool active_ = false;
    std::uint64_t cycle_ = 0;

    std::size_t ring_size_ = 0;
    std::uint64_t head_ = 0, tail_ = 0;  // absolute byte counts: read (written out) and appended
    std::uint64_t file_planned_ = 0;     // bytes the current (last) file will hold
    std::uint64_t file_records_ = 0;     // records planned into it
    Mark marks_[kMaxMarks];
    std::size_t mark_head_ = 0, mark_n_ = 0;
    std::uint32_t file_index_ = 0;
    int blocked_drains_ = 0;             // drains in a row that only met EAGAIN
    int idle_drains_ = 0;                // drains since the last one that wrote

    // Bytes written outside the ring: the file header record (built once, patched per file) or
    // the end record; the ring waits until they are out.
    const std::uint8_t* stage_ = nullptr;
    std::size_t stage_len_ = 0, stage_off_ = 0;
    bool rotate_after_stage_ = false;  // the staged end record closes the file
    std::size_t header_len_ = 0;
    RecorderCounts counts_;
    char error_[200] = {};
    alignas(8) std::uint8_t end_rec_[sizeof(RecordHeader) + sizeof(EndRecord)];
    alignas(8) std::uint8_t header_rec_[kStageCapacity];
    alignas(8) std::uint8_t ring_[kRingCapacity];
};

}  // namespace hal::log
