// Frames of a flight-recorder log (hal/log/format.hpp) for the replay source: every frame record
// with its cycle's scheduled start (from the cycle record before it), so a log recorded with
// [recorder] frame_every=N holds each frame for N cycles. Damage is skipped (the reader resyncs
// at the next good record, counted); a torn last record ends the replay like the file's end.
// Built against hal/log when the recorder's module is in the tree; without it, no log support
// (open_log() answers "not a log" and the directory/video readers remain).
#pragma once
#include <memory>
#include <string>

#include "hal/replay/frame_reader.hpp"

namespace hal::replay {

// Null with error empty: path is not a recorder log. Null with error set: it is one but cannot
// be read (the message names the byte).
std::unique_ptr<FrameReader> open_log(const std::string& path, std::string& error);

}  // namespace hal::replay
