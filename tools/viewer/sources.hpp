// Where the live viewer's cycles come from: the firmware run in this process (the simulated
// field, a replay, a recorder log: whatever the config's [camera] source says), or a running
// firmware's live socket ([viewer] socket, firmware/live_view.hpp).
#pragma once
#include <memory>
#include <string>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "firmware/live_view.hpp"
#include "tools/viewer/view.hpp"
#include "vision/pipeline.hpp"

namespace tools {

class CycleSource {
public:
    virtual ~CycleSource() = default;
    // Advances one cycle (or takes the newest record) into s. false: no more (s.status says why).
    virtual bool step(ViewState& s) = 0;
    virtual hal::Micros period_us() const = 0;
};

// The whole firmware on cfg, on the simulated clock; trial > 0 places robot and ball as thesis
// trial K of the simulated field.
class InProcessSource final : public CycleSource {
public:
    bool init(const fw::Config& cfg, int trial, std::string& error);
    bool step(ViewState& s) override;
    hal::Micros period_us() const override { return period_us_; }

private:
    hal::SimClock clock_;
    hal::MonotonicClock meter_;
    std::unique_ptr<fw::HalSet> hal_ = std::make_unique<fw::HalSet>();
    std::unique_ptr<fw::Firmware> fw_ = std::make_unique<fw::Firmware>();
    std::uint64_t last_sum_[ViewState::kMaxStages] = {}, last_n_[ViewState::kMaxStages] = {};
    hal::Micros period_us_ = 58824;
    std::string name_;
};

// A running firmware's live socket. The perception image is computed here from the served frame
// with the config's [vision] settings (the same pipeline the firmware runs).
class LiveSource final : public CycleSource {
public:
    bool init(const fw::Config& cfg, const std::string& path, std::string& error);
    bool step(ViewState& s) override;
    hal::Micros period_us() const override { return period_us_; }
    ~LiveSource() override;

private:
    int fd_ = -1;
    std::string path_;
    hal::Micros period_us_ = 58824;
    std::unique_ptr<fw::LiveRecord> rec_ = std::make_unique<fw::LiveRecord>();
    std::unique_ptr<vision::Pipeline> vision_ = std::make_unique<vision::Pipeline>();
};

}  // namespace tools
