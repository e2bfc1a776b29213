// Recorded frames as the replay source reads them: one interface for every kind of recording
// (a directory of PPM/PNG files, a recorder log, a video), read strictly in order, and a small
// registry through which a development build adds the readers that need OpenCV (PNG, video).
// The onboard build knows PPM directories (and recorder logs); nothing here allocates per frame.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "hal/clock.hpp"
#include "vision/image.hpp"

namespace hal::replay {

struct ReplayFrame {
    std::int64_t index = 0;          // 0, 1, 2 ... in recording order
    std::int64_t cycle = -1;         // the loop cycle that captured it, when the recording knows
    Micros t_capture_us = -1;        // its capture time on the recording's clock; -1 unknown
    Micros t_cycle_us = -1;          // start of the cycle that used it; -1 unknown
    vision::CaptureImage image;
};

class FrameReader {
public:
    virtual ~FrameReader() = default;
    // The next frame into out. false at the end (error() empty) or on damage (error() says
    // where: file, byte offset). Called from the capture stage: no allocation per frame.
    virtual bool next(ReplayFrame& out) = 0;
    virtual const char* error() const = 0;
    // What it plays, for messages ("42 PPM files in DIR", "log FILE").
    virtual std::string describe() const = 0;
};

// A still-image decoder for one file extension (lower case, without the dot: "png").
using ImageDecoder = bool (*)(const char* path, vision::CaptureImage& out, std::string& error);
// A reader for what the onboard readers do not take (e.g. a video file). Returns null with
// error empty when path is not its kind, null with error set when it is but cannot be read.
using ReaderFactory = std::unique_ptr<FrameReader> (*)(const std::string& path, std::string& error);

// Registration, once at start-up, before any reader is opened (tools and tests only).
void register_decoder(const char* ext, ImageDecoder d);
ImageDecoder find_decoder(const char* ext);
void register_reader(ReaderFactory f);

// Opens path: a directory of frames (PPM always; other extensions when a decoder is
// registered), a file a registered factory takes, or a file no reader takes (error, naming
// what this build can read). Init time only.
std::unique_ptr<FrameReader> open_reader(const std::string& path, std::string& error);

}  // namespace hal::replay
