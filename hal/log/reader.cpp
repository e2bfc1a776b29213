// Log reader: one record at a time, every record's CRC checked; damage and torn tails reported
// with their byte offsets; resync() scans for the next intact record.
#include "hal/log/reader.hpp"

#include <sys/types.h>

#include <cerrno>

namespace hal::log {

const char* read_status_name(ReadStatus s) {
    switch (s) {
        case ReadStatus::ok: return "ok";
        case ReadStatus::end: return "end of file";
        case ReadStatus::torn: return "torn record (the file ends inside it)";
        case ReadStatus::bad_magic: return "no record header (bad magic)";
        case ReadStatus::bad_version: return "record of a newer format version";
        case ReadStatus::bad_length: return "record length beyond the format's limit";
        case ReadStatus::bad_crc: return "CRC mismatch";
        case ReadStatus::io_error: return "read error";
    }
    return "?";
}

bool Reader::open(const char* path) {
    close();
    std::snprintf(path_, sizeof path_, "%s", path);
    f_ = std::fopen(path, "rb");
    if (!f_) {
        std::snprintf(error_, sizeof error_, "%s: cannot open: %s", path, std::strerror(errno));
        return false;
    }
    if (!buf_) buf_.reset(new std::uint8_t[kMaxPayload]);
    if (!scan_) scan_.reset(new std::uint8_t[kScanChunk]);
    pos_ = offset_ = skipped_ = 0;
    if (fseeko(f_, 0, SEEK_END) == 0) size_ = static_cast<std::uint64_t>(ftello(f_));
    error_[0] = '\0';
    return true;
}

void Reader::close() {
    if (f_) std::fclose(f_);
    f_ = nullptr;
}

void Reader::rewind() { pos_ = offset_ = skipped_ = 0; }

ReadStatus Reader::read_at(std::uint64_t pos, bool keep) {
    if (!f_) return ReadStatus::io_error;
    if (fseeko(f_, static_cast<off_t>(pos), SEEK_SET) != 0) return ReadStatus::io_error;
    RecordHeader h{};
    const std::size_t n = std::fread(&h, 1, sizeof h, f_);
    if (n == 0) return std::ferror(f_) ? ReadStatus::io_error : ReadStatus::end;
    if (n < sizeof h) return ReadStatus::torn;
    if (h.magic != kRecordMagic) return ReadStatus::bad_magic;
    if (h.version == 0 || h.version > kFormatVersion) return ReadStatus::bad_version;
    if (h.length > kMaxPayload) return ReadStatus::bad_length;
    if (std::fread(buf_.get(), 1, h.length, f_) < h.length)
        return std::ferror(f_) ? ReadStatus::io_error : ReadStatus::torn;
    if (record_crc(h, buf_.get(), h.length) != h.crc) return ReadStatus::bad_crc;
    if (keep) {
        hdr_ = h;
        pos_ = pos + sizeof h + h.length;
    }
    return ReadStatus::ok;
}

ReadStatus Reader::next() {
    // Nothing moves on anything but ok: a second call reports the same damage (resync() moves
    // past it), and a torn tail or the end of a log still being written reads on once it grows.
    offset_ = pos_;
    const ReadStatus s = read_at(pos_, true);
    if (s != ReadStatus::ok && f_ && fseeko(f_, 0, SEEK_END) == 0) size_ = static_cast<std::uint64_t>(ftello(f_));
    return s;
}

bool Reader::resync() {
    if (!f_) return false;
    const std::uint8_t* chunk = scan_.get();
    const std::uint8_t m[4] = {kRecordMagic & 0xFF, (kRecordMagic >> 8) & 0xFF, (kRecordMagic >> 16) & 0xFF,
                                kRecordMagic >> 24};
    std::uint64_t p = offset_ + 1;
    while (true) {
        if (fseeko(f_, static_cast<off_t>(p), SEEK_SET) != 0) break;
        const std::size_t n = std::fread(scan_.get(), 1, kScanChunk, f_);
        if (n < sizeof(RecordHeader)) break;
        for (std::size_t i = 0; i + 4 <= n; ++i) {
            if (chunk[i] != m[0] || chunk[i + 1] != m[1] || chunk[i + 2] != m[2] || chunk[i + 3] != m[3]) continue;
            if (read_at(p + i, false) != ReadStatus::ok) continue;
            skipped_ += p + i - offset_;
            pos_ = offset_ = p + i;
            return true;
        }
        p += n - 3;  // a magic may straddle the chunks
    }
    if (fseeko(f_, 0, SEEK_END) == 0) size_ = static_cast<std::uint64_t>(ftello(f_));
    skipped_ += size_ > offset_ ? size_ - offset_ : 0;
    pos_ = offset_ = size_;
    return false;
}

const char* Reader::describe(ReadStatus s, char* buf, std::size_t n) const {
    std::snprintf(buf, n, "%s: byte %llu of %llu: %s", path_, static_cast<unsigned long long>(offset_),
                  static_cast<unsigned long long>(size_), read_status_name(s));
    return buf;
}

bool parse_file_header(const Reader& r, FileHeader& out, const char** config_text, std::uint32_t* config_length) {
    if (r.type() != RecordType::file_header || !r.get(out)) return false;
    if (std::memcmp(out.magic, kFileMagic, sizeof kFileMagic) != 0) return false;
    if (out.stage_count > static_cast<std::uint32_t>(kMaxLogStages)) return false;
    if (sizeof(FileHeader) + static_cast<std::uint64_t>(out.config_length) > r.length()) return false;
    if (config_text) *config_text = reinterpret_cast<const char*>(r.payload()) + sizeof(FileHeader);
    if (config_length) *config_length = out.config_length;
    return true;
}

bool parse_frame(const Reader& r, FrameRecord& out, const std::uint8_t** rgb) {
    if (r.type() != RecordType::frame || !r.get(out)) return false;
    if (out.pixel_format != kPixelRgb8) return false;
    const std::uint64_t bytes = static_cast<std::uint64_t>(out.width) * out.height * 3;
    if (sizeof(FrameRecord) + bytes > r.length()) return false;
    if (rgb) *rgb = r.payload() + sizeof(FrameRecord);
    return true;
}

}  // namespace hal::log
