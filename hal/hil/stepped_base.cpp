// SteppedBase: the emulator stepped around each driver call, and the driver polled before every
// command (its handshake and link supervision only advance in poll()).
#include "hal/hil/stepped_base.hpp"

#include "hal/p2os/emulator.hpp"

namespace hal::hil {

void SteppedBase::step_emulator(Micros now_us) {
    if (emu_) emu_->step(now_us);
}

BaseStatus SteppedBase::refresh(Micros now_us) {
    step_emulator(now_us);
    status_ = inner_.poll(state_, now_us);
    ++polls_;
    return status_;
}

BaseStatus SteppedBase::command(const BaseCommand& cmd, Micros now_us) {
    // A caller that commands first and polls only on success (the firmware's actuate stage)
    // would otherwise never poll a driver that is still syncing, so it would never connect.
    refresh(now_us);
    const BaseStatus s = inner_.command(cmd, now_us);
    step_emulator(now_us);
    return s;
}

BaseStatus SteppedBase::poll(BaseState& out, Micros now_us) {
    const BaseStatus s = refresh(now_us);
    out = state_;
    return s;
}

void SteppedBase::stop(Micros now_us) {
    inner_.stop(now_us);
    step_emulator(now_us);
}

}  // namespace hal::hil
