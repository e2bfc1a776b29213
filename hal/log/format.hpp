// The flight recorder's file format, version 1: what the onboard recorder writes and what logtool,
// the replay frame source and the live viewer read. Plain fixed-layout structs, no dependencies,
// so any tool (or a Python script with struct.unpack) can read a log from this file alone.
//
// A log file is a sequence of records. Every record is a 16-byte RecordHeader followed by
// `length` payload bytes; the CRC-32C in the header covers the header's first 12 bytes and the
// payload, so a flipped bit anywhere in a record (type and length included) is caught. The first
// record of every file is a FileHeader (a rotated file starts with its own), so each file can be
// read alone. All integers and floats are little-endian IEEE (every target we build for: x86_64,
// arm64, armhf); structs are laid out without implicit padding (the static_asserts below).
//
// Reading rules (hal/log/reader.hpp implements them):
//  - a header whose magic is not kRecordMagic, whose length exceeds kMaxPayload or whose CRC does
//    not match is damage at that byte offset; a reader may scan forward for the next magic;
//  - a record cut short by the end of the file is a torn tail (the writer was killed mid-write):
//    reported with its offset and skipped; everything before it is intact;
//  - a version above the reader's own is refused; an unknown type is skipped (CRC-checked);
//  - a payload longer than the reader's struct is a newer writer that appended fields: the
//    reader takes its prefix. Shorter than the struct is damage.
#pragma once
#include <cstddef>
#include <cstdint>

namespace hal::log {

inline constexpr std::uint32_t kRecordMagic = 0x43523250u;  // bytes "P2RC" in the file
inline constexpr std::uint16_t kFormatVersion = 1;
inline constexpr std::uint32_t kMaxPayload = 1u << 20;      // a reader refuses longer records
inline constexpr char kFileMagic[8] = {'P', '2', 'D', 'X', 'L', 'O', 'G', '\0'};

enum class RecordType : std::uint16_t {
    file_header = 1,  // FileHeader + the configuration text
    cycle = 2,        // CycleRecord, one per executive cycle the telemetry stage ran in
    frame = 3,        // FrameRecord + width * height * 3 bytes of RGB, every frame_every cycles
    truth = 4,        // TruthRecord: the simulated field's ground truth (experiments --record)
    end = 5,          // EndRecord: written on a clean close or a rotation
};

struct RecordHeader {
    std::uint32_t magic;    // kRecordMagic
    std::uint16_t version;  // kFormatVersion of the writer
    std::uint16_t type;     // RecordType
    std::uint32_t length;   // payload bytes after this header
    std::uint32_t crc;      // crc32c() of the header's first 12 bytes, then of the payload
};
static_assert(sizeof(RecordHeader) == 16, "RecordHeader layout");

// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78, initial and final xor 0xFFFFFFFF: the
// CRC of iSCSI, ext4 and Btrfs; check value 0xE3069283 for "123456789"). Hardware instructions
// where the CPU has them (x86 SSE4.2, ARMv8 CRC), tables elsewhere: the same values.
// Chainable: crc32c(crc32c(0, a, n), b, m) == crc32c(0, a+b, n+m).
std::uint32_t crc32c(std::uint32_t crc, const void* data, std::size_t n);
std::uint32_t crc32c_portable(std::uint32_t crc, const void* data, std::size_t n);  // tables only
bool crc32c_hardware();  // whether crc32c() uses the CPU's instructions here
// The CRC a record header must carry for its payload.
std::uint32_t record_crc(const RecordHeader& h, const void* payload, std::size_t n);
// Same for a payload in two parts (a fixed struct, then pixels).
std::uint32_t record_crc(const RecordHeader& h, const void* a, std::size_t na, const void* b, std::size_t nb);

// ---- file header ---------------------------------------------------------------------------------
inline constexpr int kMaxLogStages = 8;

struct StageInfo {
    char name[12];            // NUL-terminated
    std::uint32_t budget_us;
    std::uint16_t every;      // rate divider
    std::uint8_t required;
    std::uint8_t after_fault; // still runs after a required stage failed in the cycle
};
static_assert(sizeof(StageInfo) == 20, "StageInfo layout");

struct FileHeader {
    char magic[8];                  // kFileMagic
    std::uint32_t format_version;   // kFormatVersion
    std::uint32_t file_index;       // 0 for the first file of a run, +1 per rotation
    std::int64_t wall_time_us;      // CLOCK_REALTIME at open, microseconds since 1970
    std::int64_t clock_us;          // the firmware's clock at open (every record's time base)
    std::uint64_t first_cycle;      // the first cycle this file can hold
    std::uint32_t period_us;        // [loop] period_us
    std::uint32_t frame_every;      // a frame record every N cycles; 0 = none
    char firmware_version[48];      // NUL-terminated, e.g. "soccer 1 (git 979ee87)"
    char model_path[128];           // [behaviors] avoid_model as given, NUL-terminated
    std::uint8_t model_sha256[32];  // SHA-256 of that file's bytes as read at start-up
    std::uint32_t simulated;        // 1: simulated clock and field
    std::uint32_t stage_count;      // entries used in stages[]
    StageInfo stages[kMaxLogStages];
    std::uint32_t config_length;    // bytes of configuration text that follow this struct
    std::uint32_t reserved;
};
static_assert(sizeof(FileHeader) == 432, "FileHeader layout");
// The payload of a file_header record is FileHeader then config_length bytes: the whole
// configuration as INI text (every key with its value, as `soccer --print-config` prints it),
// not NUL-terminated. It loads back with the firmware's config reader.

// ---- per-cycle record ---------------------------------------------------------------------------
inline constexpr std::uint32_t kNotRun = 0xFFFFFFFFu;  // stage_us[] of a stage that did not run

struct LogObject {  // vision::ObjectObservation
    std::uint8_t seen;
    std::uint8_t range_ok;
    std::uint8_t pad[2];
    std::int32_t area_px;           // in the 80 x 60 work image
    float cx, cy;                   // centroid, work-image pixels
    std::int16_t x0, y0, x1, y1;    // bounding box, work-image pixels, inclusive
    float bearing_deg;              // + = left
    float distance_cm;
};
static_assert(sizeof(LogObject) == 32, "LogObject layout");

struct LogLineFeatures {  // vision::LineFeatures, the avoid tree's inputs
    float roundness, compactness, convexity, phi, cont_length, mean_length;
    float sr_row2, sr_col2, ic_row, ic_col, ic_radius;
    std::uint8_t line_seen;
    std::uint8_t pad[3];
};
static_assert(sizeof(LogLineFeatures) == 48, "LogLineFeatures layout");

struct LogSighting {  // behaviors::Sighting
    std::int64_t last_seen_us;      // -1 = never
    float bearing_deg;
    float distance_cm;
    std::uint8_t side;              // behaviors::Side: 0 unknown, 1 left, 2 centre, 3 right
    std::uint8_t lateral;           // the last left/right side
    std::uint8_t seen_now;
    std::uint8_t pad[5];
};
static_assert(sizeof(LogSighting) == 24, "LogSighting layout");

struct LogMemory {  // behaviors::Memory
    LogSighting ball;
    LogSighting goal;
    std::int64_t wall_last_seen_us;
    float wall_tilt_deg;
    float wall_bottom_row;
    float wall_bearing_deg;
    std::uint8_t wall_seen_now;
    std::uint8_t wall_bearing_known;
    std::uint8_t ball_held;
    std::uint8_t pad;
    std::int64_t held_since_us;
    std::int64_t held_last_us;
};
static_assert(sizeof(LogMemory) == 88, "LogMemory layout");

// LogArbiter::flags bits
inline constexpr std::uint8_t kArbShotLong = 1u << 0;
inline constexpr std::uint8_t kArbStallEscape = 1u << 1;
inline constexpr std::uint8_t kArbGuarded = 1u << 2;
inline constexpr std::uint8_t kArbFiltered = 1u << 3;

struct LogArbiter {  // behaviors::ArbiterReport
    std::int64_t t_us;
    std::uint8_t winner;            // behaviors::Behaviour: 0 none, 1 finding ball, 2 approaching
                                    // ball, 3 finding goal, 4 approaching goal, 5 shooting, 6 avoiding
    std::uint8_t active;            // bit masks, bit n = Behaviour n
    std::uint8_t inhibited;
    std::uint8_t suppressed;
    std::int8_t tree_class;         // -1: not asked
    std::int8_t via;                // -1 off, else its phase
    std::uint8_t flags;             // kArb* bits
    std::uint8_t pad;
    float clearance_cm;             // 1e9: no wall known
    std::uint32_t pad2;
};
static_assert(sizeof(LogArbiter) == 24, "LogArbiter layout");

struct LogCommand {  // behaviors::MotionCommand and what actuate sent (hal::BaseCommand)
    std::int64_t t_us;
    std::int32_t trans_mm_s;        // + forward
    std::int32_t rot_deg_s;         // + counter-clockwise
    std::int32_t sent_trans_mm_s;
    std::int32_t sent_rot_deg_s;
    std::uint8_t active;            // behaviors::Behaviour
    std::uint8_t pad[7];
};
static_assert(sizeof(LogCommand) == 32, "LogCommand layout");

// LogBase::flags bits
inline constexpr std::uint8_t kBaseLeftStall = 1u << 0;
inline constexpr std::uint8_t kBaseRightStall = 1u << 1;
inline constexpr std::uint8_t kBaseMotorsEnabled = 1u << 2;
inline constexpr std::uint8_t kBaseLinkOk = 1u << 3;

struct LogBase {  // hal::BaseState after this cycle's poll
    std::int64_t t_us;              // time of the newest report used
    double x_mm, y_mm, theta_rad;   // odometry
    std::int32_t left_mm_s, right_mm_s;
    float battery_v;
    std::uint8_t flags;             // kBase* bits
    std::uint8_t front_bumpers, rear_bumpers;
    std::uint8_t status;            // hal::BaseStatus of this cycle: 0 ok, 1 link down, 2 fault
};
static_assert(sizeof(LogBase) == 48, "LogBase layout");

// CycleRecord::flags bits
inline constexpr std::uint8_t kCycSafeState = 1u << 0;     // the safe state was commanded this cycle
inline constexpr std::uint8_t kCycDeadlineMiss = 1u << 1;  // the previous cycle ended past its deadline
inline constexpr std::uint8_t kCycFrame = 1u << 2;         // a frame record of this cycle follows

struct CycleRecord {
    std::uint64_t cycle;            // executive cycle number, from 0
    std::int64_t deadline_us;       // when the cycle was scheduled to start
    std::int64_t wake_us;           // when it started
    std::int64_t capture_us;        // the frame's mid-exposure time
    std::uint32_t frame_sequence;
    std::uint8_t capture_status;    // hal::CaptureStatus: 0 ok, 1 timeout, 2 dropped, 3 corrupt, 4 device lost
    std::uint8_t flags;             // kCyc* bits
    std::uint8_t stage_ran;         // bit i: stage i ran this cycle
    std::uint8_t stage_fault;       // bit i: stage i returned a fault this cycle
    // Each stage's duration this cycle on the measuring clock, kNotRun if it did not run. The
    // telemetry stage writes the record, so its own entry is its time in the previous cycle.
    std::uint32_t stage_us[kMaxLogStages];
    LogObject ball;
    LogObject goal;
    LogObject line;
    LogLineFeatures line_features;
    std::uint32_t run_overflows;    // vision capacity reached this frame
    std::uint32_t region_overflows;
    LogMemory memory;
    LogArbiter arbiter;
    LogCommand command;
    LogBase base;
    // Totals since start-up.
    std::uint64_t safe_states;
    std::uint64_t deadline_misses;
    std::uint64_t capture_faults;   // every capture status but ok
    std::uint64_t bad_frames;
    std::uint64_t base_link_down;
    std::uint64_t base_faults;
    std::uint64_t dropped_records;  // records the recorder's ring could not take
    std::uint64_t dropped_bytes;
    std::uint32_t ring_high_water;  // most bytes waiting in the ring
    std::uint32_t ring_used;        // bytes waiting when this record was made
};
static_assert(sizeof(CycleRecord) == 488, "CycleRecord layout");

// ---- frame record -------------------------------------------------------------------------------
inline constexpr std::uint8_t kPixelRgb8 = 1;  // rows top to bottom, r g b bytes, no row padding

struct FrameRecord {
    std::uint64_t cycle;            // the cycle that captured it
    std::int64_t capture_us;        // mid-exposure time on the firmware's clock
    std::uint32_t sequence;         // the frame source's sequence number
    std::uint16_t width, height;    // 160 x 120 from the capture stage
    std::uint8_t pixel_format;      // kPixelRgb8
    std::uint8_t pad[7];
};
static_assert(sizeof(FrameRecord) == 32, "FrameRecord layout");
// Payload: FrameRecord, then width * height * 3 bytes.

// ---- ground truth (simulated field) --------------------------------------------------------------
struct TruthRecord {
    std::uint64_t cycle;            // the cycle it follows
    std::int64_t t_us;              // simulated time
    double robot_x_cm, robot_y_cm, robot_theta_rad;  // field frame: origin at the centre, x to the goal
    double ball_x_cm, ball_y_cm;
    std::uint32_t goals;
    std::uint8_t ball_held, ball_in_play, blocked, stuck;
};
static_assert(sizeof(TruthRecord) == 64, "TruthRecord layout");

// ---- end of file ---------------------------------------------------------------------------------
inline constexpr std::uint32_t kEndClosed = 0;   // the run ended
inline constexpr std::uint32_t kEndRotated = 1;  // the file reached [recorder] file_bytes

struct EndRecord {
    std::uint64_t cycles;           // cycles run so far
    std::uint64_t records;          // records this file holds (this one excluded)
    std::uint64_t dropped_records;  // since start-up
    std::uint64_t dropped_bytes;
    std::uint64_t write_errors;     // write() failures other than EAGAIN
    std::uint32_t reason;           // kEnd*
    std::uint32_t reserved;
};
static_assert(sizeof(EndRecord) == 48, "EndRecord layout");

}  // namespace hal::log
