// logtool: the flight recorder's logs read back (docs/recorder.md). info, csv, frames, plot.
#include <getopt.h>

#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "tools/cli/args.hpp"
#include "hal/log/format.hpp"
#include "tools/log/log_csv.hpp"
#include "tools/log/log_data.hpp"
#include "tools/log/log_frames.hpp"
#include "tools/log/log_plot.hpp"

namespace {

using namespace hal::log;

void usage(std::FILE* out) {
    std::fprintf(out,
                 "usage: logtool info   LOG... [--config]\n"
                 "       logtool csv    LOG... [--out FILE.csv]\n"
                 "       logtool frames LOG... --out DIR [--every N] [--scale S]\n"
                 "       logtool plot   LOG... --out FILE.png\n"
                 "  LOG: a log file, several, or a directory (its .log files in name order: a run's rotated files)\n"
                 "  info    file header (firmware, model hash, cycle table), counts, dropped records, damage;\n"
                 "          --config also prints the configuration the run had\n"
                 "  csv     one row a cycle, named columns (the ground truth too when the log has it)\n"
                 "  frames  each recorded frame as DIR/frame-CYCLE.png: camera with the recorded objects (ball\n"
                 "          red, goal blue, line yellow) beside the perception image; --every N: every Nth frame\n"
                 "  plot    trajectory, stage-time histograms with budgets, behaviour timeline, command and speed\n"
                 "exit status: 0 read whole (a torn last record after a kill is reported, not an error);\n"
                 "             1 damage inside a file (reported with its byte offset; the records around it are read);\n"
                 "             2 bad usage or a file that cannot be opened\n");
}

std::string hex(const std::uint8_t* p, int n) {
    std::string s;
    char b[3];
    for (int i = 0; i < n; ++i) {
        std::snprintf(b, sizeof b, "%02x", p[i]);
        s += b;
    }
    return s;
}

void print_header(const logtool::LogFile& f) {
    const FileHeader& h = f.header;
    const std::time_t secs = static_cast<std::time_t>(h.wall_time_us / 1000000);
    std::tm tm{};
    gmtime_r(&secs, &tm);
    char when[64];
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", &tm);
    std::printf("  format %u, %s, file %u of the run, opened %s (firmware clock %.3f s), first cycle %llu\n",
                h.format_version, h.firmware_version, h.file_index, when, static_cast<double>(h.clock_us) * 1e-6,
                static_cast<unsigned long long>(h.first_cycle));
    std::printf("  %s clock, period %u us (%.1f Hz), a frame every %u cycles%s\n", h.simulated ? "simulated" : "real",
                h.period_us, h.period_us ? 1e6 / h.period_us : 0.0, h.frame_every, h.frame_every ? "" : " (none)");
    std::printf("  avoid model %s, sha256 %s\n", h.model_path, hex(h.model_sha256, 32).c_str());
    std::printf("  cycle table:");
    for (std::uint32_t i = 0; i < h.stage_count; ++i)
        std::printf("%s %s %u us%s", i ? "," : "", h.stages[i].name, h.stages[i].budget_us,
                    h.stages[i].every > 1 ? (" /" + std::to_string(h.stages[i].every)).c_str() : "");
    std::printf("\n");
}

int info(const logtool::LogData& log, bool with_config) {
    std::map<RecordType, std::uint64_t> n;
    for (const logtool::LogFile& f : log.files) {
        std::printf("%s: %llu bytes, %llu intact records\n", f.path.c_str(), static_cast<unsigned long long>(f.size),
                    static_cast<unsigned long long>(f.records));
        if (f.has_header)
            print_header(f);
        else
            std::printf("  no file header\n");
        if (f.has_end)
            std::printf("  end record: %s, %llu records, %llu cycles run\n",
                        f.end.reason == kEndRotated ? "rotated (size limit)" : "closed cleanly",
                        static_cast<unsigned long long>(f.end.records), static_cast<unsigned long long>(f.end.cycles));
        else
            std::printf("  no end record: the run was stopped without closing the log (killed, or power lost)\n");
    }
    std::uint64_t gaps = 0;
    for (std::size_t i = 1; i < log.cycles.size(); ++i)
        if (log.cycles[i].cycle != log.cycles[i - 1].cycle + 1) ++gaps;
    std::printf("records: %zu cycle, %zu frame, %zu truth%s\n", log.cycles.size(), log.frames.size(), log.truth.size(),
                log.unknown_records ? (", " + std::to_string(log.unknown_records) + " of unknown types").c_str() : "");
    if (!log.cycles.empty()) {
        const CycleRecord& a = log.cycles.front();
        const CycleRecord& b = log.cycles.back();
        std::printf("cycles %llu..%llu (%.1f s), %llu gaps in the numbering\n", static_cast<unsigned long long>(a.cycle),
                    static_cast<unsigned long long>(b.cycle), static_cast<double>(b.deadline_us - a.deadline_us) * 1e-6,
                    static_cast<unsigned long long>(gaps));
        std::printf("dropped by the recorder (ring full): %llu records, %llu bytes; ring high water %u bytes\n",
                    static_cast<unsigned long long>(b.dropped_records), static_cast<unsigned long long>(b.dropped_bytes),
                    b.ring_high_water);
        std::printf("faults: safe states %llu, deadline misses %llu, capture faults %llu, bad frames %llu, base link "
                    "down %llu, base faults %llu\n",
                    static_cast<unsigned long long>(b.safe_states), static_cast<unsigned long long>(b.deadline_misses),
                    static_cast<unsigned long long>(b.capture_faults), static_cast<unsigned long long>(b.bad_frames),
                    static_cast<unsigned long long>(b.base_link_down), static_cast<unsigned long long>(b.base_faults));
    }
    std::size_t crc = 0;
    for (const logtool::Damage& d : log.damage)
        if (d.kind == ReadStatus::bad_crc) ++crc;
    std::printf("damage: %zu (%zu CRC errors)%s\n", log.damage.size(), crc, log.damage.empty() ? "" : ":");
    for (const logtool::Damage& d : log.damage) std::printf("  %s\n", d.message.c_str());
    if (with_config)
        if (const logtool::LogFile* h = log.first_header()) std::printf("\nconfiguration:\n%s", h->config.c_str());
    return 0;
}

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    std::string cmd;  // info, csv, frames or plot
    std::string out;
    int every = 1, scale = 3;
    bool with_config = false;
    std::vector<std::string> files;  // the logs given, directories and globs expanded
};

// The command line into `o`: kGoOn, or the exit code (0 after --help, 2 for bad usage).
int parse_options(int argc, char** argv, Options& o) {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    o.cmd = argv[1];
    const std::string& cmd = o.cmd;
    if (cmd != "info" && cmd != "csv" && cmd != "frames" && cmd != "plot") {
        std::fprintf(stderr, "logtool: unknown command \"%s\"\n", cmd.c_str());
        usage(stderr);
        return 2;
    }
    const option opts[] = {{"out", required_argument, nullptr, 'o'},   {"every", required_argument, nullptr, 'e'},
                           {"scale", required_argument, nullptr, 's'}, {"config", no_argument, nullptr, 'c'},
                           {"help", no_argument, nullptr, 'h'},        {nullptr, 0, nullptr, 0}};
    int c;
    optind = 2;
    while ((c = getopt_long(argc, argv, "o:h", opts, nullptr)) != -1) {
        switch (c) {
            case 'o': o.out = optarg; break;
            case 'e': if (!cli::int_arg("logtool", "--every", optarg, 1, 1000000000, o.every)) return 2; break;
            case 's': if (!cli::int_arg("logtool", "--scale", optarg, 1, 32, o.scale)) return 2; break;
            case 'c': o.with_config = true; break;
            case 'h': usage(stdout); return 0;
            default: usage(stderr); return 2;
        }
    }
    if (o.every < 1 || o.scale < 1 || o.scale > 8) {
        std::fprintf(stderr, "logtool: --every needs N >= 1, --scale 1 to 8\n");
        return 2;
    }
    for (int i = optind; i < argc; ++i) {
        std::string err;
        const std::vector<std::string> f = logtool::expand(argv[i], err);
        if (!err.empty()) {
            std::fprintf(stderr, "logtool: %s\n", err.c_str());
            return 2;
        }
        o.files.insert(o.files.end(), f.begin(), f.end());
    }
    if (o.files.empty()) {
        std::fprintf(stderr, "logtool: %s: no log given\n", cmd.c_str());
        return 2;
    }
    if ((cmd == "frames" || cmd == "plot") && o.out.empty()) {
        std::fprintf(stderr, "logtool: %s needs --out\n", cmd.c_str());
        return 2;
    }
    return kGoOn;
}

// The command on the loaded log: its exit code before the damage check (2: it failed).
int run_command(const Options& o, const logtool::LogData& log) {
    std::string err;
    int rc = 0;
    if (o.cmd == "info") {
        rc = info(log, o.with_config);
    } else if (o.cmd == "csv") {
        std::FILE* f = o.out.empty() ? stdout : std::fopen(o.out.c_str(), "w");
        if (!f) {
            std::fprintf(stderr, "logtool: %s: %s\n", o.out.c_str(), std::strerror(errno));
            return 2;
        }
        logtool::write_csv(log, f);
        if (f != stdout && std::fclose(f) != 0) rc = 2;
        if (f != stdout) std::printf("logtool: %zu rows to %s\n", log.cycles.size(), o.out.c_str());
    } else if (o.cmd == "frames") {
        int written = 0;
        if (!logtool::write_frames(o.files, log, o.out, o.every, o.scale, written, err)) {
            std::fprintf(stderr, "logtool: %s\n", err.c_str());
            return 2;
        }
        std::printf("logtool: %d frames to %s/\n", written, o.out.c_str());
    } else if (o.cmd == "plot") {
        if (!logtool::write_plot(log, o.out, err)) {
            std::fprintf(stderr, "logtool: %s\n", err.c_str());
            return 2;
        }
        std::printf("logtool: %s (%zu cycles)\n", o.out.c_str(), log.cycles.size());
    }
    return rc;
}

int run(const Options& o) {
    logtool::LogData log;
    std::string err;
    if (!logtool::load(o.files, log, err)) {
        std::fprintf(stderr, "logtool: %s\n", err.c_str());
        return 2;
    }
    // Damage first, on stderr, whatever the command: what follows is what was intact.
    if (o.cmd != "info")
        for (const logtool::Damage& d : log.damage) std::fprintf(stderr, "logtool: %s\n", d.message.c_str());
    const int rc = run_command(o, log);
    if (rc == 0 && !log.torn_only()) return 1;
    return rc;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
