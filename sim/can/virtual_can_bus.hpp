#pragma once
// VirtualCanBus: an in-process CAN bus for any number of endpoints, each a
// hal::CanBus, deterministic and stepped with a clock (no threads, no sleeps).
//
// Model: send() from endpoint i puts the frame "on the wire" with a delivery
// time (the bus time of the last step() + the configured latency + any
// injected delay). step(now) advances the bus time and delivers every due
// frame, in due-time then send order, to every other endpoint whose filters
// pass it (a sender does not receive its own frames, like CAN_RAW's default).
// Arrival stamps are the step time at delivery.
//
// Capacity is fixed at construction: endpoints, frames in flight (send()
// answers NoRoom when the wire is full: back-pressure) and each endpoint's
// receive queue (overflow drops the frame and counts rx_overruns). Nothing
// allocates after construction.
//
// Fault injection, per sending endpoint, on frames whose id matches
// (id & match_mask) == (match_id & match_mask): drop, corrupt (one data bit
// flipped, the frame still delivered: a bit error past the CAN CRC, or a
// gateway fault), duplicate (delivered twice), reorder (held back so the next
// frames overtake it), delay (added latency). Each as a probability drawn
// from the bus's seeded generator, and as "the next n matching frames".
// Bus-off per endpoint: its send() answers Error, it receives nothing, its
// state() is BusOff. A babbling node: an endpoint that floods the bus with
// `frames_per_step` frames of `id` on every step, before any other frame is
// delivered, filling the other endpoints' receive queues.
#include <cstdint>
#include <vector>

#include "hal/can_bus.hpp"

namespace ovicut::sim {

struct VirtualCanOptions {
  std::size_t endpoints = 2;
  std::size_t wire_capacity = 1024;  // frames in flight, all endpoints
  std::size_t rx_capacity = 512;     // per endpoint receive queue
  hal::Nanos latency = 0;            // wire latency per frame
  std::uint64_t seed = 1;
};

struct CanFaults {
  std::uint32_t match_id = 0, match_mask = 0;  // mask 0 = every frame
  double drop_p = 0, corrupt_p = 0, duplicate_p = 0, reorder_p = 0;
  int drop_next = 0, corrupt_next = 0, duplicate_next = 0, reorder_next = 0;
  hal::Nanos delay = 0;                        // extra latency for matching frames
  hal::Nanos reorder_hold = hal::ms_to_ns(5);  // how long a reordered frame is held
};

class VirtualCanBus;

class VirtualCanEndpoint final : public hal::CanBus {
 public:
  [[nodiscard]] hal::SendResult send(const hal::CanFrame& frame) override;
  [[nodiscard]] bool receive(hal::CanFrame& out) override;
  [[nodiscard]] hal::BusState state() const override;
  [[nodiscard]] hal::CanCounters counters() const override { return counters_; }
  bool set_filters(std::span<const hal::CanFilter> filters) override;
  [[nodiscard]] std::size_t pending() const { return rx_count_; }

 private:
  friend class VirtualCanBus;
  VirtualCanBus* bus_ = nullptr;
  std::size_t index_ = 0;
  std::vector<hal::CanFrame> rx_;
  std::size_t rx_head_ = 0, rx_count_ = 0;
  std::array<hal::CanFilter, hal::kMaxCanFilters> filters_{};
  std::size_t n_filters_ = 0;
  hal::CanCounters counters_;
  CanFaults faults_;
  bool bus_off_ = false;
  std::uint32_t babble_id_ = 0;
  int babble_per_step_ = 0;
  bool push(const hal::CanFrame& f);
};

class VirtualCanBus {
 public:
  explicit VirtualCanBus(VirtualCanOptions options = {});
  VirtualCanBus(const VirtualCanBus&) = delete;
  VirtualCanBus& operator=(const VirtualCanBus&) = delete;

  [[nodiscard]] std::size_t size() const { return endpoints_.size(); }
  VirtualCanEndpoint& endpoint(std::size_t i) { return endpoints_[i]; }

  // Advance the bus to `now` (monotonic; an earlier time is ignored) and
  // deliver the due frames.
  void step(hal::Nanos now);
  [[nodiscard]] hal::Nanos now() const { return now_; }
  [[nodiscard]] std::size_t in_flight() const { return wire_count_; }

  // Faults on frames sent by endpoint i (replaces the previous set).
  void set_faults(std::size_t i, const CanFaults& f) { endpoints_[i].faults_ = f; }
  void clear_faults(std::size_t i) { endpoints_[i].faults_ = CanFaults{}; }
  void set_bus_off(std::size_t i, bool off);
  // Endpoint i floods `frames_per_step` frames of `id` per step (0 stops it).
  void set_babbling(std::size_t i, std::uint32_t id, int frames_per_step);

  struct Stats {
    std::uint64_t dropped = 0, corrupted = 0, duplicated = 0, reordered = 0, delivered = 0;
  };
  [[nodiscard]] const Stats& stats() const { return stats_; }

 private:
  friend class VirtualCanEndpoint;
  struct InFlight {
    hal::CanFrame frame;
    hal::Nanos due = 0;
    std::uint64_t order = 0;
    std::size_t from = 0;
  };
  hal::SendResult transmit(std::size_t from, const hal::CanFrame& f);
  bool enqueue(std::size_t from, const hal::CanFrame& f, hal::Nanos due);
  void deliver(std::size_t from, const hal::CanFrame& f);
  bool chance(double p);
  static bool take(int& n) {
    if (n > 0) {
      --n;
      return true;
    }
    return false;
  }

  VirtualCanOptions opt_;
  std::vector<VirtualCanEndpoint> endpoints_;
  std::vector<InFlight> wire_;  // a binary heap on (due, order); capacity reserved
  std::size_t wire_count_ = 0;
  hal::Nanos now_ = 0;
  std::uint64_t order_ = 0;
  std::uint64_t rng_;
  Stats stats_;
};

}  // namespace ovicut::sim
