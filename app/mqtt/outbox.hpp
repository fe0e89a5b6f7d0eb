#pragma once
// Outbox: the alarms and cycle records on their way to the broker, on disk
// beside the journal until the broker has PUBACKed them (docs/mqtt.md).
//
// - Every message gets the next per-cell sequence number (one sequence for
//   the whole outbox, kept across restarts), put into its JSON as "seq".
// - append() writes the message's line (no fsync); sync() fsyncs the file and
//   makes what was appended before it publishable: a message is never sent
//   before it is on disk, so a crash cannot reuse a sequence number the
//   broker has already seen.
// - ack(seq) writes an acknowledgement line (not fsynced: a lost one means
//   the message is sent again, a duplicate with the same seq).
// - Bounded at max_records unacknowledged messages. The last free place is
//   kept for an MQTT_OUTBOX_FULL alarm; after it, new messages are dropped
//   (their sequence numbers are still used up, so the supervisor sees the
//   gap) until the outbox has drained to half, when an MQTT_OUTBOX_FULL
//   "cleared" message says how many were dropped. The journal keeps them all.
// - Thread-safe (one mutex): the journal's writer thread appends, the
//   publisher's thread takes and acknowledges. Never used by the cycle.
//
// File: one line per event, "E <seq> <topic> <json>", "A <seq>", and after a
// compaction "N <next seq>" first. A line cut short by a crash is skipped.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace ovicut::mqtt {

struct OutboxEntry {
  std::uint64_t seq = 0;
  std::string topic;
  std::string payload;
};

class Outbox {
 public:
  // topic_prefix: "site/area/line/cell/" for the outbox's own alarm.
  Outbox(std::string path, std::size_t max_records, std::string alarms_topic);
  ~Outbox();
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;

  // Reads what a previous run left (unacknowledged messages stay, in order),
  // rewrites the file compacted. False with "PATH: what" in *error.
  bool open(std::string* error);
  void close();

  // Adds the message ("seq" is set in payload); false when it was dropped (full).
  bool append(const std::string& topic, nlohmann::json payload);
  void sync();

  // The oldest durable unacknowledged message; false if none.
  bool front(OutboxEntry& out);
  void ack(std::uint64_t seq);

  [[nodiscard]] std::size_t pending();
  [[nodiscard]] std::uint64_t dropped();
  [[nodiscard]] std::uint64_t next_seq();
  [[nodiscard]] std::uint64_t write_errors();
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  bool append_locked(const std::string& topic, nlohmann::json& payload);
  void write_line(std::string_view line);
  void compact_locked();

  std::string path_;
  std::size_t max_;
  std::string alarms_topic_;
  std::mutex mu_;
  int fd_ = -1;
  std::deque<OutboxEntry> pending_;
  std::size_t durable_ = 0;  // pending_[0..durable_) are fsynced
  std::size_t appended_since_sync_ = 0;
  std::uint64_t next_seq_ = 1;
  std::uint64_t dropped_ = 0;
  std::uint64_t dropped_from_ = 0;  // first seq dropped in the current overflow
  bool overflow_ = false;
  std::uint64_t write_errors_ = 0;
  std::size_t acks_since_compact_ = 0;
};

}  // namespace ovicut::mqtt
