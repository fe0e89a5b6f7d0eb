#include "app/mqtt/outbox.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>

#include "app/mqtt/mqtt_time.hpp"
#include "app/support/atomic_file.hpp"

namespace ovicut::mqtt {
namespace {
constexpr std::size_t kCompactEvery = 1024;  // acknowledgements between rewrites

bool parse_u64(std::string_view s, std::uint64_t& out) {
  if (s.empty() || s.size() > 19) return false;
  out = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    out = out * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return true;
}
}  // namespace

Outbox::Outbox(std::string path, std::size_t max_records, std::string alarms_topic)
    : path_(std::move(path)), max_(max_records < 4 ? 4 : max_records), alarms_topic_(std::move(alarms_topic)) {}

Outbox::~Outbox() { close(); }

bool Outbox::open(std::string* error) {
  std::lock_guard<std::mutex> lk(mu_);
  if (fd_ >= 0) return true;
  // What a previous run left: entries minus acknowledgements, in file order.
  std::ifstream in(path_, std::ios::binary);
  std::deque<OutboxEntry> entries;
  std::set<std::uint64_t> acked;
  std::string line;
  while (in && std::getline(in, line)) {
    if (in.eof()) break;  // no '\n': cut short by a crash
    if (line.size() < 3 || line[1] != ' ') continue;
    const std::string_view rest = std::string_view(line).substr(2);
    std::uint64_t seq = 0;
    if (line[0] == 'A' || line[0] == 'N') {
      if (!parse_u64(rest, seq)) continue;
      if (line[0] == 'A') acked.insert(seq);
      if (line[0] == 'N' && seq > next_seq_) next_seq_ = seq;
    } else if (line[0] == 'E') {
      const auto sp1 = rest.find(' ');
      const auto sp2 = sp1 == std::string_view::npos ? sp1 : rest.find(' ', sp1 + 1);
      if (sp2 == std::string_view::npos || !parse_u64(rest.substr(0, sp1), seq)) continue;
      OutboxEntry e;
      e.seq = seq;
      e.topic = std::string(rest.substr(sp1 + 1, sp2 - sp1 - 1));
      e.payload = std::string(rest.substr(sp2 + 1));
      if (seq >= next_seq_) next_seq_ = seq + 1;
      entries.push_back(std::move(e));
    }
  }
  for (auto& e : entries)
    if (acked.count(e.seq) == 0) pending_.push_back(std::move(e));
  durable_ = pending_.size();
  compact_locked();
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0640);
  if (fd_ < 0) {
    if (error) *error = path_ + ": cannot open the MQTT outbox: " + std::strerror(errno);
    return false;
  }
  return true;
}

void Outbox::close() {
  std::lock_guard<std::mutex> lk(mu_);
  if (fd_ < 0) return;
  ::fsync(fd_);
  ::close(fd_);
  fd_ = -1;
}

void Outbox::compact_locked() {
  std::string out = "N " + std::to_string(next_seq_) + "\n";
  for (const auto& e : pending_) out += "E " + std::to_string(e.seq) + " " + e.topic + " " + e.payload + "\n";
  if (!app::write_file_atomically(path_, out)) ++write_errors_;
  if (fd_ >= 0) {  // the old file was replaced: append to the new one
    ::close(fd_);
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0640);
    if (fd_ < 0) ++write_errors_;
  }
  acks_since_compact_ = 0;
}

void Outbox::write_line(std::string_view line) {
  if (fd_ < 0) {
    ++write_errors_;
    return;
  }
  std::size_t off = 0;
  for (int tries = 0; off < line.size() && tries < 16; ++tries) {
    const ssize_t n = ::write(fd_, line.data() + off, line.size() - off);
    if (n > 0)
      off += static_cast<std::size_t>(n);
    else if (n < 0 && errno != EINTR && errno != EAGAIN)
      break;
  }
  if (off < line.size()) ++write_errors_;
}

bool Outbox::append_locked(const std::string& topic, nlohmann::json& payload) {
  const std::uint64_t seq = next_seq_++;
  payload["seq"] = seq;
  OutboxEntry e;
  e.seq = seq;
  e.topic = topic;
  e.payload = payload.dump();  // one line: JSON strings escape control characters
  write_line("E " + std::to_string(seq) + " " + e.topic + " " + e.payload + "\n");
  pending_.push_back(std::move(e));
  ++appended_since_sync_;
  return true;
}

bool Outbox::append(const std::string& topic, nlohmann::json payload) {
  std::lock_guard<std::mutex> lk(mu_);
  if (overflow_) {
    ++dropped_;
    ++next_seq_;  // used up: the supervisor sees the gap
    return false;
  }
  if (pending_.size() + 1 >= max_) {
    // The last place: the alarm saying from which seq messages are dropped.
    overflow_ = true;
    dropped_from_ = next_seq_ + 1;
    nlohmann::json a = {{"event", "raised"},
                        {"code", "MQTT_OUTBOX_FULL"},
                        {"text", "MQTT outbox full: alarms and cycle records are dropped (the journal keeps them)"},
                        {"time", iso8601_ms(wall_now_ns())},
                        {"carcass_id", 0},
                        {"first_dropped_seq", dropped_from_}};
    append_locked(alarms_topic_, a);
    ++dropped_;
    ++next_seq_;
    return false;
  }
  return append_locked(topic, payload);
}

void Outbox::sync() {
  std::lock_guard<std::mutex> lk(mu_);
  if (fd_ >= 0 && appended_since_sync_ > 0 && ::fsync(fd_) != 0) ++write_errors_;
  appended_since_sync_ = 0;
  durable_ = pending_.size();
}

bool Outbox::front(OutboxEntry& out) {
  std::lock_guard<std::mutex> lk(mu_);
  if (durable_ == 0 || pending_.empty()) return false;
  out = pending_.front();
  return true;
}

void Outbox::ack(std::uint64_t seq) {
  std::lock_guard<std::mutex> lk(mu_);
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    if (pending_[i].seq != seq) continue;
    pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(i));
    if (i < durable_) --durable_;
    write_line("A " + std::to_string(seq) + "\n");
    ++acks_since_compact_;
    break;
  }
  if (overflow_ && pending_.size() <= max_ / 2) {
    overflow_ = false;
    nlohmann::json a = {
        {"event", "cleared"},
        {"code", "MQTT_OUTBOX_FULL"},
        {"text", "MQTT outbox drained: messages were dropped (seq first_dropped_seq..last_dropped_seq)"},
        {"time", iso8601_ms(wall_now_ns())},
        {"carcass_id", 0},
        {"first_dropped_seq", dropped_from_},
        {"last_dropped_seq", next_seq_ - 1}};
    append_locked(alarms_topic_, a);
    if (fd_ >= 0 && ::fsync(fd_) != 0) ++write_errors_;
    appended_since_sync_ = 0;
    durable_ = pending_.size();
  }
  if (acks_since_compact_ >= kCompactEvery && durable_ == pending_.size()) compact_locked();
}

std::size_t Outbox::pending() {
  std::lock_guard<std::mutex> lk(mu_);
  return pending_.size();
}
std::uint64_t Outbox::dropped() {
  std::lock_guard<std::mutex> lk(mu_);
  return dropped_;
}
std::uint64_t Outbox::next_seq() {
  std::lock_guard<std::mutex> lk(mu_);
  return next_seq_;
}
std::uint64_t Outbox::write_errors() {
  std::lock_guard<std::mutex> lk(mu_);
  return write_errors_;
}

}  // namespace ovicut::mqtt
