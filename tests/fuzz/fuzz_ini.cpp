// libFuzzer target for the config reader: arbitrary bytes as an INI file through
// fw::load_config_text, with two properties beyond "no crash, no sanitizer report":
// (1) a config that loads prints (--print-config) to a text that loads again and prints the same;
// (2) any value without NUL and with valid UTF-8 survives fw::ini_quote and the reader unchanged.
// The first input byte picks the part used as a value for (2). Built by `make fuzz` / `make
// fuzz-short` with clang (mk/harden.mk); the entry point exists only with -DHARDEN_FUZZ_MAIN,
// so the test build runs ini_fuzz_one() on the seed corpus instead (test_fuzz_harden_replay.cpp).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "firmware/config.hpp"
#include "firmware/ini_text.hpp"

namespace {
void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "fuzz_ini: property broken: %s\n", what);
        std::abort();
    }
}

std::string printed(const fw::Config& c) {
    char* buf = nullptr;
    std::size_t n = 0;
    std::FILE* f = open_memstream(&buf, &n);
    fw::print_config_reference(f, c);
    std::fclose(f);
    std::string s(buf, n);
    std::free(buf);
    return s;
}

struct One final : fw::IniHandler {
    std::string value;
    int calls = 0;
    bool on_value(const std::string&, const std::string&, const std::string& v, std::string&) override {
        value = v;
        ++calls;
        return true;
    }
};
}  // namespace

extern "C" int ini_fuzz_one(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    static fw::Config cfg;  // big: keep it off the stack
    cfg = fw::Config{};
    std::string err;
    if (fw::load_config_text("fuzz.ini", text, cfg, err, true)) {
        const std::string once = printed(cfg);
        static fw::Config again;
        again = fw::Config{};
        std::string err2;
        check(fw::load_config_text("printed.ini", once, again, err2), "printed config does not load");
        check(printed(again) == once, "printed config does not print the same");
    } else {
        check(err.rfind("fuzz.ini:", 0) == 0, "error does not name the file");
    }
    // (2): a slice of the input as one value.
    if (size > 0) {
        const std::size_t start = 1 + data[0] % 8;
        const std::string v = start < size ? text.substr(start, 1000) : std::string();
        One h;
        std::string e;
        const bool ok = fw::parse_ini("v.ini", "[s]\nk = " + fw::ini_quote(v) + "\n", h, e);
        const bool nul = v.find('\0') != std::string::npos;
        if (ok) {
            check(h.calls == 1 && h.value == v, "quoted value reads back different");
        } else {
            // Refused only for a NUL or bytes that are not UTF-8, and then with its line.
            check(e.rfind("v.ini:2: ", 0) == 0, "quoted value refused without its line");
            check(nul || e.find("not UTF-8") != std::string::npos, "a quotable value was refused");
        }
    }
    return 0;
}

#ifdef HARDEN_FUZZ_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return ini_fuzz_one(data, size);
}
#endif
