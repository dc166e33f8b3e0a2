#pragma once
// BusScanner against in-process firmware_if::Drive nodes. A FakeNode puts a
// few answers in front of its Drive, the way other drives differ: an SDO
// abort for chosen (index, sub), extra expedited objects (0x6502), a device
// name 0x1008 served only by segmented upload, silence after N requests.
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/hal_can/bus_scanner.hpp"

namespace tissueq::hal_can::test {

namespace fi = tissueq::firmware_if;

struct FakeNode {
  explicit FakeNode(std::uint8_t node, std::uint16_t heartbeat_ms = 0)
      : drive(fi::DriveConfig{node, 0, heartbeat_ms}) {}
  explicit FakeNode(const fi::DriveConfig& c) : drive(c) {}
  fi::Drive drive;
  std::map<std::uint32_t, std::uint32_t> aborts;  // (index << 8 | sub) -> abort code
  std::map<std::uint32_t, std::uint32_t> values;  // extra u32 objects, expedited
  std::string name;                               // 0x1008 (segmented) when not empty
  int answer_requests = -1;                       // >= 0: silent after that many SDOs
  int requests = 0;
  std::size_t seg_pos = 0;
  int seg_toggle = -1;  // -1: no segmented transfer in progress

  static std::uint32_t key(std::uint16_t i, std::uint8_t s) {
    return (static_cast<std::uint32_t>(i) << 8) | s;
  }
  fi::CanFrame reply(std::uint8_t cmd, std::uint16_t index, std::uint8_t sub,
                     std::uint32_t v) const {
    fi::CanFrame f;
    f.id = 0x580 + drive.node();
    f.len = 8;
    f.data[0] = cmd;
    fi::put_u16(f.data + 1, index);
    f.data[3] = sub;
    fi::put_u32(f.data + 4, v);
    return f;
  }
  // true when this frame was answered (or swallowed) here instead of by the drive.
  bool handle(const fi::CanFrame& f, fi::Outbox& out) {
    if (f.id != 0x600u + drive.node() || f.len != 8) return false;
    if (answer_requests >= 0 && requests++ >= answer_requests) return true;  // mute
    const std::uint8_t cs = f.data[0] >> 5;
    const std::uint16_t index = fi::get_u16(f.data + 1);
    const std::uint8_t sub = f.data[3];
    if (cs == 3 && seg_toggle >= 0) return segment(f, out);
    if (cs != 2) return false;
    if (auto a = aborts.find(key(index, sub)); a != aborts.end()) {
      out.push(reply(0x80, index, sub, a->second));
    } else if (auto v = values.find(key(index, sub)); v != values.end()) {
      out.push(reply(0x43, index, sub, v->second));
    } else if (index == 0x1008 && sub == 0 && !name.empty()) {
      out.push(reply(0x41, index, sub, static_cast<std::uint32_t>(name.size())));
      seg_pos = 0;
      seg_toggle = 0;
    } else {
      return false;
    }
    return true;
  }
  bool segment(const fi::CanFrame& f, fi::Outbox& out) {
    const int t = (f.data[0] >> 4) & 1;
    fi::CanFrame r;
    r.id = 0x580 + drive.node();
    r.len = 8;
    if (t != seg_toggle) {
      r = reply(0x80, 0x1008, 0, 0x05030000);
      seg_toggle = -1;
      out.push(r);
      return true;
    }
    const std::size_t take = std::min<std::size_t>(7, name.size() - seg_pos);
    std::memcpy(r.data + 1, name.data() + seg_pos, take);
    seg_pos += take;
    const bool last = seg_pos >= name.size();
    r.data[0] = static_cast<std::uint8_t>((t << 4) | ((7 - take) << 1) | (last ? 1 : 0));
    seg_toggle = last ? -1 : 1 - t;
    out.push(r);
    return true;
  }
};

struct ScanRig {
  std::vector<std::unique_ptr<FakeNode>> nodes;
  std::vector<fi::CanFrame> rx;  // nodes -> scanner
  std::uint64_t now_us = 0;
  std::unique_ptr<BusScanner> scanner = std::make_unique<BusScanner>();
  std::uint64_t allocations = 0;   // by the scanner's calls, counted by the guard
  std::vector<fi::CanFrame> sent;  // every frame the scanner put on the bus

  FakeNode& add(std::uint8_t node, std::uint16_t heartbeat_ms = 0) {
    nodes.push_back(std::make_unique<FakeNode>(node, heartbeat_ms));
    return *nodes.back();
  }
  FakeNode& add(const fi::DriveConfig& c) {
    nodes.push_back(std::make_unique<FakeNode>(c));
    return *nodes.back();
  }
  void take(const fi::Outbox& o) {
    for (std::size_t i = 0; i < o.size(); ++i) rx.push_back(o[i]);
  }
  void power_on() {
    for (auto& n : nodes) {
      fi::Outbox o;
      n->drive.power_on(now_us, o);
      take(o);
    }
  }
  void send(const fi::CanFrame& f) {
    sent.push_back(f);
    for (auto& n : nodes) {
      fi::Outbox o;
      if (!n->handle(f, o)) n->drive.on_frame(f, now_us, o);
      take(o);
    }
  }
  // Runs the scan to kDone (1 ms per step; power_on_at_us: the nodes boot then).
  BusScanner::Phase run(const ScanOptions& opt, std::int64_t power_on_at_us = 0,
                        int max_steps = 200000) {
    if (!scanner->configure(opt)) return BusScanner::Phase::kIdle;
    rx.reserve(1 << 16);
    if (power_on_at_us < 0) {  // booted before the scan listened: only the probe finds them
      power_on();
      rx.clear();
    }
    scanner->begin(now_us);
    for (int i = 0; i < max_steps; ++i) {
      if (power_on_at_us >= 0 && now_us == static_cast<std::uint64_t>(power_on_at_us)) power_on();
      std::vector<fi::CanFrame> in;
      in.swap(rx);
      fi::Outbox out;
      tissueq::test::alloc_guard_arm();
      for (const fi::CanFrame& f : in) scanner->on_frame(f, now_us);
      const BusScanner::Phase p = scanner->step(now_us, out);
      allocations += tissueq::test::alloc_guard_disarm();
      for (std::size_t k = 0; k < out.size(); ++k) send(out[k]);
      if (p == BusScanner::Phase::kDone) return p;
      now_us += 1000;
      for (auto& n : nodes) {
        fi::Outbox o;
        n->drive.on_tick(now_us, o);
        take(o);
      }
    }
    return scanner->phase();
  }
};

inline ScanOptions nodes_1_to(int last) {
  ScanOptions o;
  for (int n = 1; n <= last; ++n) o.nodes[static_cast<std::size_t>(n)] = true;
  return o;
}

}  // namespace tissueq::hal_can::test
