#include "sim/can/virtual_can_bus.hpp"

#include <algorithm>

namespace ovicut::sim {
namespace {
// A later (due, order) sorts first: std heaps are max-heaps.
struct Later {
  template <typename T>
  bool operator()(const T& a, const T& b) const {
    return a.due != b.due ? a.due > b.due : a.order > b.order;
  }
};
}  // namespace

VirtualCanBus::VirtualCanBus(VirtualCanOptions options)
    : opt_(options), endpoints_(options.endpoints), rng_(options.seed * 0x9E3779B97F4A7C15ull + 1) {
  for (std::size_t i = 0; i < endpoints_.size(); ++i) {
    endpoints_[i].bus_ = this;
    endpoints_[i].index_ = i;
    endpoints_[i].rx_.resize(std::max<std::size_t>(opt_.rx_capacity, 1));
  }
  wire_.reserve(std::max<std::size_t>(opt_.wire_capacity, 1));
}

bool VirtualCanBus::chance(double p) {
  if (p <= 0) return false;
  // xorshift64*: deterministic per seed, no allocation.
  rng_ ^= rng_ >> 12;
  rng_ ^= rng_ << 25;
  rng_ ^= rng_ >> 27;
  const std::uint64_t r = rng_ * 2685821657736338717ull;
  return static_cast<double>(r >> 11) * (1.0 / 9007199254740992.0) < p;
}

bool VirtualCanBus::enqueue(std::size_t from, const hal::CanFrame& f, hal::Nanos due) {
  if (wire_.size() == wire_.capacity()) return false;
  wire_.push_back(InFlight{f, due, order_++, from});
  std::push_heap(wire_.begin(), wire_.end(), Later{});
  wire_count_ = wire_.size();
  return true;
}

hal::SendResult VirtualCanBus::transmit(std::size_t from, const hal::CanFrame& in) {
  VirtualCanEndpoint& ep = endpoints_[from];
  if (ep.bus_off_ || !hal::can_frame_valid(in)) {
    ++ep.counters_.tx_errors;
    return hal::SendResult::Error;
  }
  if (wire_.size() + 2 > wire_.capacity()) {  // room for a duplicate too
    ++ep.counters_.tx_no_room;
    return hal::SendResult::NoRoom;
  }
  ++ep.counters_.tx_frames;
  CanFaults& fl = ep.faults_;
  hal::CanFrame f = in;
  f.stamp = 0;
  const bool match = (f.id & fl.match_mask) == (fl.match_id & fl.match_mask);
  hal::Nanos due = now_ + opt_.latency;
  if (match) {
    if (take(fl.drop_next) || chance(fl.drop_p)) {
      ++stats_.dropped;
      return hal::SendResult::Sent;  // lost on the wire: the sender cannot know
    }
    if (take(fl.corrupt_next) || chance(fl.corrupt_p)) {
      rng_ ^= rng_ << 13;
      rng_ ^= rng_ >> 7;
      rng_ ^= rng_ << 17;
      if (f.dlc > 0) {
        const auto bit = static_cast<unsigned>(rng_ % (8u * f.dlc));
        f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
      } else {
        f.id ^= 1u << (rng_ % 11);
      }
      ++stats_.corrupted;
    }
    due += fl.delay;
    if (take(fl.reorder_next) || chance(fl.reorder_p)) {
      due += fl.reorder_hold;
      ++stats_.reordered;
    }
    if (take(fl.duplicate_next) || chance(fl.duplicate_p)) {
      enqueue(from, f, due);
      ++stats_.duplicated;
    }
  }
  enqueue(from, f, due);
  return hal::SendResult::Sent;
}

void VirtualCanBus::deliver(std::size_t from, const hal::CanFrame& f) {
  for (std::size_t i = 0; i < endpoints_.size(); ++i) {
    if (i == from) continue;
    VirtualCanEndpoint& ep = endpoints_[i];
    if (ep.bus_off_) continue;
    if (!hal::can_filter_pass({ep.filters_.data(), ep.n_filters_}, f)) continue;
    hal::CanFrame g = f;
    g.stamp = now_;
    ep.push(g);
  }
  ++stats_.delivered;
}

void VirtualCanBus::step(hal::Nanos now) {
  if (now > now_) now_ = now;
  for (std::size_t i = 0; i < endpoints_.size(); ++i) {
    VirtualCanEndpoint& ep = endpoints_[i];
    if (ep.bus_off_ || ep.babble_per_step_ <= 0) continue;
    hal::CanFrame b;
    b.id = ep.babble_id_;
    b.dlc = 8;
    b.data.fill(0xA5);
    for (int k = 0; k < ep.babble_per_step_; ++k) {
      ++ep.counters_.tx_frames;
      deliver(i, b);
    }
  }
  while (!wire_.empty() && wire_.front().due <= now_) {
    std::pop_heap(wire_.begin(), wire_.end(), Later{});
    const InFlight x = wire_.back();
    wire_.pop_back();
    if (!endpoints_[x.from].bus_off_) deliver(x.from, x.frame);
  }
  wire_count_ = wire_.size();
}

void VirtualCanBus::set_bus_off(std::size_t i, bool off) {
  VirtualCanEndpoint& ep = endpoints_[i];
  if (off && !ep.bus_off_) {
    ++ep.counters_.bus_off_events;
    ep.rx_count_ = 0;
  }
  ep.bus_off_ = off;
}

void VirtualCanBus::set_babbling(std::size_t i, std::uint32_t id, int frames_per_step) {
  endpoints_[i].babble_id_ = id & hal::kCanStdIdMask;
  endpoints_[i].babble_per_step_ = frames_per_step;
}

// ---- endpoint -------------------------------------------------------------

bool VirtualCanEndpoint::push(const hal::CanFrame& f) {
  if (rx_count_ == rx_.size()) {
    ++counters_.rx_overruns;
    return false;
  }
  rx_[(rx_head_ + rx_count_) % rx_.size()] = f;
  ++rx_count_;
  return true;
}

hal::SendResult VirtualCanEndpoint::send(const hal::CanFrame& frame) { return bus_->transmit(index_, frame); }

bool VirtualCanEndpoint::receive(hal::CanFrame& out) {
  if (rx_count_ == 0) return false;
  out = rx_[rx_head_];
  rx_head_ = (rx_head_ + 1) % rx_.size();
  --rx_count_;
  ++counters_.rx_frames;
  return true;
}

hal::BusState VirtualCanEndpoint::state() const {
  return bus_off_ ? hal::BusState::BusOff : hal::BusState::ErrorActive;
}

bool VirtualCanEndpoint::set_filters(std::span<const hal::CanFilter> filters) {
  if (filters.size() > hal::kMaxCanFilters) return false;
  n_filters_ = filters.size();
  for (std::size_t i = 0; i < n_filters_; ++i) filters_[i] = filters[i];
  return true;
}

}  // namespace ovicut::sim
