#include "tissueq/firmware_if/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

namespace tissueq::firmware_if {

static_assert(sizeof(CanFrame) == sizeof(can_frame));
static_assert(offsetof(CanFrame, len) == offsetof(can_frame, len));
static_assert(offsetof(CanFrame, data) == offsetof(can_frame, data));

std::uint64_t realtime_us() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000ull +
         static_cast<std::uint64_t>(ts.tv_nsec) / 1000ull;
}

SocketCan::~SocketCan() {
  close();
}

void SocketCan::set_error(const char* what) noexcept {
  errno_ = errno;
  std::snprintf(error_, sizeof error_, "%s: %s", what, std::strerror(errno));
}

bool SocketCan::open(const char* iface) noexcept {
  close();
  fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd_ < 0) {
    set_error("socket(PF_CAN)");
    return false;
  }
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", iface);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
    set_error("ioctl(SIOCGIFINDEX)");
    close();
    return false;
  }
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) < 0) {
    set_error("setsockopt(SO_TIMESTAMP)");
    close();
    return false;
  }
  if (::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) < 0) {
    set_error("setsockopt(SO_RXQ_OVFL)");
    close();
    return false;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    set_error("bind(CAN_RAW)");
    close();
    return false;
  }
  return true;
}

void SocketCan::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  drops_.reset();
}

bool SocketCan::set_receive_buffer(int bytes) noexcept {
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) < 0) {
    set_error("setsockopt(SO_RCVBUF)");
    return false;
  }
  return true;
}

int SocketCan::receive_buffer() const noexcept {
  int v = 0;
  socklen_t n = sizeof v;
  return ::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &v, &n) < 0 ? -1 : v;
}

bool SocketCan::send(const CanFrame& f) noexcept {
  can_frame k{};
  // Error frames keep their whole class mask (CAN_ERR_MASK, 29 bits): tests
  // write them raw on vcan to play a controller reporting a bus error.
  const bool wide = (f.flags & (frame_flag::kExtended | frame_flag::kError)) != 0;
  k.can_id = f.id & (wide ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (f.flags & frame_flag::kExtended) k.can_id |= CAN_EFF_FLAG;
  if (f.flags & frame_flag::kRemote) k.can_id |= CAN_RTR_FLAG;
  if (f.flags & frame_flag::kError) k.can_id |= CAN_ERR_FLAG;
  k.len = f.len > 8 ? 8 : f.len;
  std::memcpy(k.data, f.data, 8);
  const ssize_t n = ::write(fd_, &k, sizeof k);
  if (n != static_cast<ssize_t>(sizeof k)) {
    set_error("write(can)");
    return false;
  }
  return true;
}

int SocketCan::receive(CanFrame& f, std::uint64_t& stamp_us, int timeout_us) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_us < 0 ? -1 : (timeout_us + 999) / 1000;
  const int r = ::poll(&p, 1, ms);
  if (r == 0 || (r < 0 && errno == EINTR)) return 0;
  if (r < 0) {
    set_error("poll(can)");
    return -1;
  }
  can_frame k{};
  iovec iov{&k, sizeof k};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, 0);
  if (n < 0) {
    if (errno == EINTR || errno == EAGAIN) return 0;
    set_error("recvmsg(can)");
    return -1;
  }
  if (n != static_cast<ssize_t>(sizeof k)) return 0;  // CAN FD or short: not ours
  f = CanFrame{};
  f.flags = 0;
  if (k.can_id & CAN_EFF_FLAG) f.flags |= frame_flag::kExtended;
  if (k.can_id & CAN_RTR_FLAG) f.flags |= frame_flag::kRemote;
  if (k.can_id & CAN_ERR_FLAG) f.flags |= frame_flag::kError;
  // Error frames: the id is the error class mask (CAN_ERR_MASK), not an 11-bit id.
  const bool wide = (k.can_id & (CAN_EFF_FLAG | CAN_ERR_FLAG)) != 0;
  f.id = k.can_id & (wide ? CAN_EFF_MASK : CAN_SFF_MASK);
  f.len = k.len;  // the kernel guarantees <= 8 for classic frames
  std::memcpy(f.data, k.data, 8);
  stamp_us = realtime_us();
  std::uint32_t dropped = 0;  // no SO_RXQ_OVFL cmsg: the count is 0
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      stamp_us = static_cast<std::uint64_t>(tv.tv_sec) * 1000000ull +
                 static_cast<std::uint64_t>(tv.tv_usec);
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
    }
  }
  (void)drops_.advance(dropped);
  return 1;
}

}  // namespace tissueq::firmware_if
