// Loading a log for the tools: every file's records through the onboard reader, damage listed
// with its byte offset and the count of records read before it.
#include "tools/log/log_data.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "behaviors/memory.hpp"
#include "behaviors/motion.hpp"

namespace logtool {

using namespace hal::log;

const LogFile* LogData::first_header() const {
    for (const LogFile& f : files)
        if (f.has_header) return &f;
    return nullptr;
}

bool LogData::torn_only() const {
    for (const Damage& d : damage)
        if (!(d.tail && d.kind == ReadStatus::torn)) return false;
    return true;
}

std::vector<std::string> expand(const std::string& path, std::string& error) {
    std::vector<std::string> out;
    struct stat st{};
    if (stat(path.c_str(), &st) != 0) {
        error = path + ": " + std::strerror(errno);
        return out;
    }
    if (!S_ISDIR(st.st_mode)) {
        out.push_back(path);
        return out;
    }
    DIR* d = opendir(path.c_str());
    if (!d) {
        error = path + ": " + std::strerror(errno);
        return out;
    }
    while (dirent* e = readdir(d)) {
        const std::string n = e->d_name;
        if (n.size() > 4 && n.compare(n.size() - 4, 4, ".log") == 0) out.push_back(path + "/" + n);
    }
    closedir(d);
    std::sort(out.begin(), out.end());
    if (out.empty()) error = path + ": no .log files in this directory";
    return out;
}

namespace {

template <class T>
bool take(const Reader& r, std::vector<T>& v) {
    T t{};
    if (!r.get(t)) return false;
    v.push_back(t);
    return true;
}

// Reads one file's records, calling on_record for each intact one; damage goes to out.
bool scan(const std::string& path, std::vector<Damage>& damage, LogFile& lf,
          const std::function<void(const Reader&)>& on_record, std::string& error) {
    Reader r;
    if (!r.open(path.c_str())) {
        error = r.error();
        return false;
    }
    lf.path = path;
    lf.size = r.file_size();
    while (true) {
        const ReadStatus s = r.next();
        if (s == ReadStatus::end) break;
        if (s == ReadStatus::ok) {
            ++lf.records;
            on_record(r);
            continue;
        }
        Damage d;
        d.file = path;
        d.offset = r.offset();
        d.kind = s;
        const std::uint64_t before = r.skipped_bytes();
        const bool more = r.resync();
        d.skipped = r.skipped_bytes() - before;
        d.tail = !more;
        char buf[640];
        std::snprintf(buf, sizeof buf, "%s: byte %llu of %llu: %s; %llu records before it read%s", path.c_str(),
                      static_cast<unsigned long long>(d.offset), static_cast<unsigned long long>(lf.size),
                      read_status_name(s), static_cast<unsigned long long>(lf.records),
                      more ? (", reading on from byte " + std::to_string(r.offset())).c_str()
                           : (s == ReadStatus::torn ? ", the last record is cut short (writer stopped mid-write)"
                                                    : ", nothing intact after it"));
        d.message = buf;
        damage.push_back(d);
        if (!more) break;
    }
    return true;
}

}  // namespace

bool load(const std::vector<std::string>& files, LogData& out, std::string& error) {
    out = LogData{};
    for (const std::string& path : files) {
        LogFile lf;
        const bool ok = scan(path, out.damage, lf, [&](const Reader& r) {
            switch (r.type()) {
                case RecordType::file_header: {
                    const char* text = nullptr;
                    std::uint32_t n = 0;
                    if (!lf.has_header && parse_file_header(r, lf.header, &text, &n)) {
                        lf.has_header = true;
                        lf.config.assign(text, n);
                    }
                    break;
                }
                case RecordType::cycle: take(r, out.cycles); break;
                case RecordType::truth: take(r, out.truth); break;
                case RecordType::frame: {
                    FrameRecord f{};
                    if (parse_frame(r, f, nullptr)) out.frames.push_back(f);
                    break;
                }
                case RecordType::end:
                    lf.has_end = r.get(lf.end);
                    break;
                default: ++out.unknown_records; break;
            }
        }, error);
        if (!ok) return false;
        out.files.push_back(lf);
    }
    return true;
}

bool for_each_frame(const std::vector<std::string>& files,
                    const std::function<void(const FrameRecord&, const std::uint8_t*)>& fn, std::string& error) {
    std::vector<Damage> ignored;
    for (const std::string& path : files) {
        LogFile lf;
        const bool ok = scan(path, ignored, lf, [&](const Reader& r) {
            FrameRecord f{};
            const std::uint8_t* rgb = nullptr;
            if (r.type() == RecordType::frame && parse_frame(r, f, &rgb)) fn(f, rgb);
        }, error);
        if (!ok) return false;
    }
    return true;
}

const char* behaviour_label(std::uint8_t b) {
    return b < static_cast<std::uint8_t>(behaviors::Behaviour::count) ? behaviors::behaviour_name(static_cast<behaviors::Behaviour>(b))
                                                                       : "?";
}

const char* side_label(std::uint8_t s) { return s <= 3 ? behaviors::side_name(static_cast<behaviors::Side>(s)) : "?"; }

}  // namespace logtool
