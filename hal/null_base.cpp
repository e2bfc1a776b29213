// The absent base: every command is logged in the counters, nothing leaves the process.
#include "hal/null_base.hpp"

namespace hal {

BaseStatus NullBase::command(const BaseCommand& cmd, Micros now_us) {
    last_ = cmd;
    last_us_ = now_us;
    ++commands_;
    if (cmd.trans_mm_s != 0 || cmd.rot_deg_s != 0) ++moving_;
    return BaseStatus::ok;
}

BaseStatus NullBase::poll(BaseState& out, Micros now_us) {
    out = BaseState{};
    out.t_us = now_us;
    out.link_ok = false;  // no odometry to trust
    return BaseStatus::ok;
}

void NullBase::stop(Micros now_us) {
    last_ = BaseCommand{};
    last_us_ = now_us;
    ++stops_;
}

}  // namespace hal
