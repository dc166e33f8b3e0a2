#include "tissueq/hal_can/can_arm.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <sys/socket.h>

#include <array>
#include <cerrno>
#include <ctime>

namespace tissueq::hal_can {

std::uint64_t CanArm::now_us() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000ull +
         static_cast<std::uint64_t>(ts.tv_nsec) / 1000ull;
}

const char* CanArm::last_error() const noexcept {
  if (master_.phase() == CanMaster::Phase::kFailed) return master_.failure_text();
  return io_failed_ ? bus_.error() : "";
}

rt::Status CanArm::configure(const char* iface, const CanArmConfig& cfg) noexcept {
  configured_ = false;
  const rt::Status v = master_.configure(cfg);
  if (!v) return v;
  io_failed_ = true;  // until the socket is up, last_error() is the socket's
  if (!bus_.open(iface)) return rt::Status::error(rt::Reason::kIoError);
  const int fd = bus_.fd();
  // Our COB-ids only: heartbeat, EMCY, TPDO1..4 (the feedback may be in any of
  // them: a fixed mapping is used as the drive has it) and SDO responses.
  std::array<can_filter, 7 * hal::kMaxAxes> filters{};
  std::size_t n = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(cfg.axis_count); ++i)
    for (std::uint32_t base :
         {fi::cob::kHeartbeat, fi::cob::kEmcy, fi::cob::tpdo(1), fi::cob::tpdo(2), fi::cob::tpdo(3),
          fi::cob::tpdo(4), fi::cob::kSdoTx})
      filters[n++] =
          can_filter{base + cfg.axes[i].node, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
  const can_err_mask_t err = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_ACK;
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(n * sizeof(can_filter))) < 0 ||
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err, sizeof err) < 0 || flags < 0 ||
      ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0 ||
      !bus_.set_receive_buffer(fi::rx_buffer_request_bytes(cfg.axis_count, cfg.max_missed_tpdo))) {
    bus_.close();
    return rt::Status::error(rt::Reason::kIoError);
  }
  rx_buffer_bytes_ = bus_.receive_buffer();
  io_failed_ = false;
  configured_ = true;
  return rt::Status::ok();
}

void CanArm::log_rx(const fi::CanFrame& f, std::uint64_t stamp_us) noexcept {
  if (log_ != nullptr) (void)log_->push(LoggedFrame{stamp_us, f, false});
}

// One received frame: logged, its queue-drop count taken, given to the master.
void CanArm::take(const fi::CanFrame& f, std::uint64_t stamp_us) noexcept {
  log_rx(f, stamp_us);
  master_.counters().rx_queue_dropped = static_cast<std::uint32_t>(bus_.rx_dropped());
  master_.on_frame(f, now_us());
}

void CanArm::drain() noexcept {
  for (int i = 0; i < kMaxRxPerCycle; ++i) {
    fi::CanFrame f;
    std::uint64_t stamp = 0;
    const int r = bus_.receive(f, stamp, 0);
    if (r <= 0) {
      if (r < 0) io_failed_ = true;
      return;
    }
    take(f, stamp);
  }
}

rt::Status CanArm::flush(fi::Outbox& out) noexcept {
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (bus_.send(out[i])) {
      if (log_ != nullptr) (void)log_->push(LoggedFrame{fi::realtime_us(), out[i], true});
      continue;
    }
    const int e = bus_.last_errno();
    if (e == ENOBUFS || e == EAGAIN) {
      ++master_.counters().back_pressure;
      return rt::Status::error(rt::Reason::kWouldBlock);
    }
    io_failed_ = true;
    return rt::Status::error(rt::Reason::kIoError);
  }
  return rt::Status::ok();
}

rt::Status CanArm::run_until(bool shutdown) noexcept {
  const std::uint64_t period = master_.config().period_us;
  std::uint64_t next = now_us();
  if (shutdown)
    master_.begin_shutdown(next);
  else
    master_.begin_startup(next);
  for (;;) {
    // Take frames until the next period starts (poll with the time left).
    for (std::uint64_t t = now_us(); t < next; t = now_us()) {
      fi::CanFrame f;
      std::uint64_t stamp = 0;
      const int r = bus_.receive(f, stamp, static_cast<int>(next - t));
      if (r < 0) return rt::Status::error(rt::Reason::kIoError);
      if (r > 0) take(f, stamp);
    }
    next += period;
    fi::Outbox out;
    const CanMaster::Phase p = master_.step(now_us(), out);
    const rt::Status s = flush(out);
    if (s.reason == rt::Reason::kIoError) return s;
    if (p == CanMaster::Phase::kFailed) return rt::Status::error(master_.failure_reason());
    if (p == (shutdown ? CanMaster::Phase::kOff : CanMaster::Phase::kRunning))
      return rt::Status::ok();
  }
}

rt::Status CanArm::enable() noexcept {
  if (!configured_) return rt::Status::error(rt::Reason::kNotConfigured);
  return run_until(false);
}

rt::Status CanArm::disable() noexcept {
  if (!configured_) return rt::Status::error(rt::Reason::kNotConfigured);
  return run_until(true);
}

rt::Status CanArm::quick_stop() noexcept {
  if (!configured_) return rt::Status::error(rt::Reason::kNotConfigured);
  fi::Outbox out;
  (void)master_.quick_stop(out);
  const rt::Status s = flush(out);
  return s ? s : rt::Status::error(rt::Reason::kIoError);
}

rt::Status CanArm::read(hal::ArmState& out) noexcept {
  if (!configured_) return rt::Status::error(rt::Reason::kNotConfigured);
  io_failed_ = false;
  drain();
  fi::Outbox tx;
  const rt::Status s = master_.read_cycle(now_us(), out, tx);
  if (tx.size() != 0) (void)flush(tx);
  if (!s.is_fail_safe() && io_failed_) return rt::Status::error(rt::Reason::kIoError);
  return s;
}

rt::Status CanArm::write(const hal::ArmCommand& cmd) noexcept {
  if (!configured_) return rt::Status::error(rt::Reason::kNotConfigured);
  fi::Outbox out;
  const rt::Status s = master_.write_cycle(cmd, out);
  const rt::Status f = flush(out);
  return s.is_fail_safe() || !s ? s : f;
}

}  // namespace tissueq::hal_can
