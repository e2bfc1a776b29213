// The [vision] keys of the INI file as text: one key/value applier (the INI reader calls it for
// each line of the section) and the writer of the section (tools/calibrate).
#pragma once
#include <cstdio>

#include "vision/vision_config.hpp"

namespace vision {

// Keys: classifier = linear|bruce|alife; ball_lo / ball_hi (and goal_, line_) = six levels
// "R G B H U V" (0..255; lo > hi on a channel = wrapped range); <class>_min_area_px;
// <class>_enabled = true|false; resize_factor; ball_radius_cm; line_height_cm; alife_seed;
// alife_agents; alife_steps_per_frame. Setting <class>_lo or _hi enables the class (a later
// <class>_enabled = false disables it again; the writer puts _enabled after them).
// Returns false with *error = a static message naming the problem when the key is unknown or
// the value is malformed or out of range.
bool set_vision_key(VisionConfig& cfg, const char* key, const char* value, const char** error);

// Writes "[vision]" and every key with the values of cfg.
void write_vision_section(std::FILE* out, const VisionConfig& cfg);

}  // namespace vision
