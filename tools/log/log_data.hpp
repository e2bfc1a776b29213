// A flight-recorder log loaded for the tools (logtool, the viewer): every intact record of one or
// more files (a run's rotated files, in order), with each damage found, where and what it was.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hal/log/format.hpp"
#include "hal/log/reader.hpp"

namespace logtool {

struct Damage {
    std::string file;
    std::uint64_t offset = 0;        // where the damaged record starts
    hal::log::ReadStatus kind = hal::log::ReadStatus::ok;
    std::uint64_t skipped = 0;       // bytes passed over to the next intact record
    bool tail = false;               // nothing intact after it: a torn (or damaged) last record
    std::string message;             // "FILE: byte N of S: ..., K records before it read"
};

struct LogFile {
    std::string path;
    std::uint64_t size = 0;
    bool has_header = false;
    hal::log::FileHeader header{};
    std::string config;              // the configuration text of its header
    std::uint64_t records = 0;       // intact records, the header included
    bool has_end = false;
    hal::log::EndRecord end{};
};

struct LogData {
    std::vector<LogFile> files;
    std::vector<hal::log::CycleRecord> cycles;
    std::vector<hal::log::TruthRecord> truth;
    std::vector<hal::log::FrameRecord> frames;  // headers only; pixels through for_each_frame()
    std::vector<Damage> damage;
    std::uint64_t unknown_records = 0;          // types this tool does not know (skipped)

    const LogFile* first_header() const;
    bool torn_only() const;  // no damage but (at most) torn tails
};

// The log files named by path: a file, or a directory (its *.log files, in name order).
std::vector<std::string> expand(const std::string& path, std::string& error);

// Loads every intact record of the files; damage is listed, not fatal. false only when a file
// cannot be opened (error says which and why).
bool load(const std::vector<std::string>& files, LogData& out, std::string& error);

// Calls fn for each frame record of the files (intact ones), with its pixels.
bool for_each_frame(const std::vector<std::string>& files,
                    const std::function<void(const hal::log::FrameRecord&, const std::uint8_t* rgb)>& fn,
                    std::string& error);

const char* behaviour_label(std::uint8_t b);
const char* side_label(std::uint8_t s);

}  // namespace logtool
