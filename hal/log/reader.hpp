// Reads a flight-recorder log (hal/log/format.hpp) record by record: CRC check, torn-tail and
// damage detection with byte offsets, and resynchronisation past a damaged record. Onboard-usable
// (the replay frame source reads logs with it): the one payload buffer is allocated by the
// first open(), reading records allocates nothing.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

#include "hal/log/format.hpp"

namespace hal::log {

enum class ReadStatus : std::uint8_t {
    ok,           // a whole record with a matching CRC: header() / payload() hold it
    end,          // clean end of file
    torn,         // the file ends inside the record at offset(): a writer killed mid-write
    bad_magic,    // no record header at offset()
    bad_version,  // written by a newer format version than this reader's
    bad_length,   // the header's length is beyond kMaxPayload
    bad_crc,      // the record at offset() is whole but its CRC does not match
    io_error,     // read() failed
};
const char* read_status_name(ReadStatus s);
inline bool is_damage(ReadStatus s) { return s != ReadStatus::ok && s != ReadStatus::end; }

class Reader {
public:
    // false with a message (path and the system's reason) in error().
    bool open(const char* path);
    void close();
    ~Reader() { close(); }

    // Reads the record at the current position and moves past it. On anything but ok the
    // position stays: the same damage again until resync(); a torn tail or the end of a log
    // still being written reads on once the file has grown.
    ReadStatus next();
    // After damage: scans forward for the next record whose header and CRC check out and
    // positions there (true), or reaches the end of the file (false). skipped_bytes() says how
    // many bytes were passed over.
    bool resync();
    // Back to the file's first byte.
    void rewind();

    const RecordHeader& header() const { return hdr_; }
    RecordType type() const { return static_cast<RecordType>(hdr_.type); }
    const std::uint8_t* payload() const { return buf_.get(); }
    std::uint32_t length() const { return hdr_.length; }
    std::uint64_t offset() const { return offset_; }        // start of the record (or of the damage)
    std::uint64_t file_size() const { return size_; }
    std::uint64_t skipped_bytes() const { return skipped_; }
    const char* path() const { return path_; }
    const char* error() const { return error_; }
    // "PATH: byte N: torn record (...)" for the last status; buf must hold about 200 bytes.
    const char* describe(ReadStatus s, char* buf, std::size_t n) const;

    // The payload as T: false when shorter than T (damage); a longer payload (a newer writer
    // appended fields) gives its prefix.
    template <class T>
    bool get(T& out) const {
        if (hdr_.length < sizeof(T)) return false;
        std::memcpy(&out, buf_.get(), sizeof(T));
        return true;
    }

private:
    ReadStatus read_at(std::uint64_t pos, bool keep);
    std::FILE* f_ = nullptr;
    std::unique_ptr<std::uint8_t[]> buf_;   // kMaxPayload bytes, from the first open()
    std::unique_ptr<std::uint8_t[]> scan_;  // kScanChunk bytes for resync(), from the first open()
    static constexpr std::size_t kScanChunk = 1 << 16;
    RecordHeader hdr_{};
    std::uint64_t pos_ = 0, offset_ = 0, size_ = 0, skipped_ = 0;
    char path_[256] = {};
    char error_[320] = {};
};

// A file_header record's parts: false when the payload is not a FileHeader with its text.
bool parse_file_header(const Reader& r, FileHeader& out, const char** config_text, std::uint32_t* config_length);
// A frame record's parts: false when the sizes disagree with the length.
bool parse_frame(const Reader& r, FrameRecord& out, const std::uint8_t** rgb);

}  // namespace hal::log
