#pragma once
// An in-process bus for unit tests: a master-side frame goes to every drive,
// and whatever the drives answer comes back in `rx`.
#include <vector>

#include "tissueq/firmware_if/drive.hpp"

namespace tissueq::firmware_if::test {

struct Loopback {
  std::vector<Drive*> drives;
  std::vector<CanFrame> rx;  // drive -> master, in order
  std::uint64_t now_us = 0;

  void send(const CanFrame& f) {
    for (Drive* d : drives) {
      Outbox out;
      d->on_frame(f, now_us, out);
      for (std::size_t i = 0; i < out.size(); ++i) deliver(out[i], d);
    }
  }
  void tick(std::uint64_t us) {
    now_us += us;
    for (Drive* d : drives) {
      Outbox out;
      d->on_tick(now_us, out);
      for (std::size_t i = 0; i < out.size(); ++i) deliver(out[i], d);
    }
  }
  // A drive's frame reaches the master and the other drives (heartbeats).
  void deliver(const CanFrame& f, Drive* from) {
    rx.push_back(f);
    for (Drive* d : drives) {
      if (d == from) continue;
      Outbox out;
      d->on_frame(f, now_us, out);
    }
  }
};

}  // namespace tissueq::firmware_if::test
