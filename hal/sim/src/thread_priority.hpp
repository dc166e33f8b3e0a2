#pragma once
// The sim plant and its renderer are the lowest priority of a run: on a small
// machine (the HIL VM) the drive emulator and the vision tracker must not
// starve behind them (tq-rt is SCHED_FIFO anyway). Per-thread nice 10.
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace tissueq::hal_sim::detail {

inline void lower_this_thread() noexcept {
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
}

}  // namespace tissueq::hal_sim::detail
