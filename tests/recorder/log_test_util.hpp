// Helpers for the recorder tests: a scratch directory, sinks that stand in for a disk (in memory,
// slow, stuck), and reading a whole log back.
#pragma once
#include <dirent.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/log/reader.hpp"
#include "hal/log/recorder.hpp"

namespace logtest {

// A fresh directory under $TMPDIR (or /tmp), removed with its files at the end.
class ScratchDir {
public:
    ScratchDir() {
        const char* t = std::getenv("TMPDIR");
        std::string tmpl = std::string(t && *t ? t : "/tmp") + "/soccer-rec-XXXXXX";
        std::vector<char> b(tmpl.begin(), tmpl.end());
        b.push_back('\0');
        if (mkdtemp(b.data())) path_ = b.data();
    }
    ~ScratchDir() {
        for (const std::string& f : files()) unlink(f.c_str());
        rmdir(path_.c_str());
    }
    const std::string& path() const { return path_; }
    // Files in it, sorted by name (full paths).
    std::vector<std::string> files() const { return list(path_); }
    static std::vector<std::string> list(const std::string& dir) {
        std::vector<std::string> out;
        DIR* d = opendir(dir.c_str());
        if (!d) return out;
        while (dirent* e = readdir(d))
            if (e->d_name[0] != '.') out.push_back(dir + "/" + e->d_name);
        closedir(d);
        std::sort(out.begin(), out.end());
        return out;
    }

private:
    std::string path_;
};

// A disk in memory. accept_per_call caps each write (a short write); block makes every write
// fail with EAGAIN; cost_us advances the meter clock per write (a slow disk).
class MemSink final : public hal::log::Sink {
public:
    std::vector<std::vector<std::uint8_t>> files;
    std::size_t accept_per_call = SIZE_MAX;
    bool block = false;
    hal::SimClock* meter = nullptr;
    hal::Micros cost_us = 0;
    int calls = 0;

    bool open_file(std::uint32_t, char*, std::size_t) override {
        files.emplace_back();
        return true;
    }
    long write(const iovec* v, int cnt, bool) override {
        ++calls;
        if (meter) meter->advance_us(cost_us);
        if (block) {
            errno = EAGAIN;
            return -1;
        }
        std::size_t done = 0;
        for (int i = 0; i < cnt && done < accept_per_call; ++i) {
            const std::size_t k = std::min(v[i].iov_len, accept_per_call - done);
            const auto* p = static_cast<const std::uint8_t*>(v[i].iov_base);
            files.back().insert(files.back().end(), p, p + k);
            done += k;
        }
        return static_cast<long>(done);
    }
    void close_file() override {}
};

inline bool write_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    return std::fclose(f) == 0 && ok;
}

struct Rec {
    hal::log::RecordType type;
    std::uint64_t offset;
    std::vector<std::uint8_t> payload;
};

struct ReadBack {
    std::vector<Rec> records;
    std::vector<std::uint64_t> damage;  // offsets of damage (a torn tail included)
    std::vector<hal::log::ReadStatus> damage_kind;
    bool opened = false;
};

// Every intact record of a file, resynchronising past damage (r: a reader to reuse).
inline ReadBack read_all(const std::string& path, hal::log::Reader& r) {
    ReadBack out;
    if (!r.open(path.c_str())) return out;
    out.opened = true;
    while (true) {
        const hal::log::ReadStatus s = r.next();
        if (s == hal::log::ReadStatus::end) break;
        if (s == hal::log::ReadStatus::ok) {
            out.records.push_back({r.type(), r.offset(), std::vector<std::uint8_t>(r.payload(), r.payload() + r.length())});
            continue;
        }
        out.damage.push_back(r.offset());
        out.damage_kind.push_back(s);
        if (!r.resync()) break;
    }
    return out;
}
inline ReadBack read_all(const std::string& path) {
    hal::log::Reader r;
    return read_all(path, r);
}

}  // namespace logtest
