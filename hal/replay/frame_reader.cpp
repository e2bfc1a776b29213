// The reader registry and the directory reader: frames are the directory's image files in name
// order; a name ending in "_<digits>us.<ext>" carries the frame's capture time (tools/grab
// writes such names); "..._labels.<ext>" files beside them are ground truth, not frames.
#include "hal/replay/frame_reader.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <vector>

#include "hal/replay/log_reader.hpp"
#include "hal/replay/ppm.hpp"

namespace hal::replay {

namespace {

struct Decoder {
    char ext[8];
    ImageDecoder fn;
};
Decoder g_decoders[8];
int g_n_decoders = 0;
ReaderFactory g_factories[4];
int g_n_factories = 0;

bool ppm_decoder(const char* path, vision::CaptureImage& out, std::string& error) {
    return read_ppm(path, out, error);
}

// The onboard decoder is always the first entry, whoever registers first.
void builtin_decoders() {
    if (g_n_decoders > 0) return;
    std::strcpy(g_decoders[0].ext, "ppm");
    g_decoders[0].fn = ppm_decoder;
    g_n_decoders = 1;
}

std::string lower_ext(const std::string& name) {
    const std::size_t dot = name.rfind('.');
    if (dot == std::string::npos) return {};
    std::string e = name.substr(dot + 1);
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

// "..._<digits>us.<ext>" -> the digits; -1 when the name carries no time.
Micros time_in_name(const std::string& name) {
    const std::size_t dot = name.rfind('.');
    if (dot == std::string::npos || dot < 3 || name.compare(dot - 2, 2, "us") != 0) return -1;
    std::size_t b = dot - 2;
    while (b > 0 && std::isdigit(static_cast<unsigned char>(name[b - 1]))) --b;
    if (b == dot - 2 || b == 0 || name[b - 1] != '_' || dot - 2 - b > 18) return -1;
    return std::stoll(name.substr(b, dot - 2 - b));
}

class DirReader final : public FrameReader {
public:
    DirReader(std::string dir, std::vector<std::string> files, std::vector<ImageDecoder> dec)
        : dir_(std::move(dir)), files_(std::move(files)), dec_(std::move(dec)) {}
    bool next(ReplayFrame& out) override {
        if (at_ >= files_.size()) return false;
        const std::string& name = files_[at_];
        path_.assign(dir_);  // capacity reserved at open: no allocation per frame
        path_ += '/';
        path_ += name;
        if (!dec_[at_](path_.c_str(), out.image, err_)) return false;
        out.index = static_cast<std::int64_t>(at_);
        out.cycle = static_cast<std::int64_t>(at_);
        out.t_capture_us = time_in_name(name);
        out.t_cycle_us = -1;
        ++at_;
        return true;
    }
    const char* error() const override { return err_.c_str(); }
    std::string describe() const override {
        return std::to_string(files_.size()) + " image files in " + dir_;
    }
    void reserve() {
        std::size_t longest = 0;
        for (const std::string& f : files_) longest = std::max(longest, f.size());
        path_.reserve(dir_.size() + longest + 2);
        err_.reserve(512);
    }

private:
    std::string dir_;
    std::vector<std::string> files_;
    std::vector<ImageDecoder> dec_;
    std::size_t at_ = 0;
    std::string path_, err_;
};

std::unique_ptr<FrameReader> open_dir(const std::string& dir, std::string& error) {
    DIR* d = opendir(dir.c_str());
    if (!d) {
        error = dir + ": cannot open the directory";
        return nullptr;
    }
    std::vector<std::string> names;
    std::string skipped;
    while (dirent* e = readdir(d)) {
        const std::string n = e->d_name;
        if (n.empty() || n[0] == '.') continue;
        if (n.find("_labels.") != std::string::npos) continue;  // ground truth beside a frame (tools/grab)
        const std::string ext = lower_ext(n);
        if (find_decoder(ext.c_str()))
            names.push_back(n);
        else if (ext == "png" || ext == "jpg" || ext == "jpeg")
            skipped = n;
    }
    closedir(d);
    if (names.empty()) {
        error = dir + ": no frames (.ppm files";
        error += g_n_decoders > 1 ? ", or the extensions this build decodes)" : "; PNG needs a development build such as tools/viewer, or convert with tools/grab --ppm)";
        if (!skipped.empty()) error += "; e.g. " + skipped + " cannot be decoded here";
        return nullptr;
    }
    std::sort(names.begin(), names.end());
    std::vector<ImageDecoder> dec;
    for (const std::string& n : names) dec.push_back(find_decoder(lower_ext(n).c_str()));
    auto r = std::make_unique<DirReader>(dir, std::move(names), std::move(dec));
    r->reserve();
    return r;
}

}  // namespace

void register_decoder(const char* ext, ImageDecoder d) {
    builtin_decoders();
    for (int i = 0; i < g_n_decoders; ++i)
        if (std::strcmp(g_decoders[i].ext, ext) == 0) {
            g_decoders[i].fn = d;
            return;
        }
    if (g_n_decoders >= 8 || std::strlen(ext) >= sizeof g_decoders[0].ext) return;
    std::strcpy(g_decoders[g_n_decoders].ext, ext);
    g_decoders[g_n_decoders++].fn = d;
}

ImageDecoder find_decoder(const char* ext) {
    builtin_decoders();
    for (int i = 0; i < g_n_decoders; ++i)
        if (std::strcmp(g_decoders[i].ext, ext) == 0) return g_decoders[i].fn;
    return nullptr;
}

void register_reader(ReaderFactory f) {
    for (int i = 0; i < g_n_factories; ++i)
        if (g_factories[i] == f) return;
    if (g_n_factories < 4) g_factories[g_n_factories++] = f;
}

std::unique_ptr<FrameReader> open_reader(const std::string& path, std::string& error) {
    error.clear();
    builtin_decoders();
    struct stat sb;
    if (stat(path.c_str(), &sb) != 0) {
        error = path + ": no such file or directory";
        return nullptr;
    }
    if (S_ISDIR(sb.st_mode)) return open_dir(path, error);
    if (std::unique_ptr<FrameReader> log = open_log(path, error)) return log;
    if (!error.empty()) return nullptr;
    for (int i = 0; i < g_n_factories; ++i) {
        std::unique_ptr<FrameReader> r = g_factories[i](path, error);
        if (r || !error.empty()) return r;
    }
    error = path + ": not a frame directory nor a recorder log" +
            (g_n_factories ? std::string(" nor a file this build replays") :
                             std::string("; video files replay in a development build (tools/viewer)"));
    return nullptr;
}

}  // namespace hal::replay
