#pragma once
// Where the stages' events go: one line buffer (kMaxEventBytes, allocated at init), the sequence number,
// the sink, and the fault counts. An event the sink refuses, or that does not fit the line, is counted as
// `event_lost` and does not consume a sequence number. No allocation after init().
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "firmware_like/events/json_writer.hpp"
#include "firmware_like/events/loop_events.hpp"
#include "firmware_like/loop/faults.hpp"
#include "hal/event_sink.hpp"

namespace taskrec::loop {

class EventLog {
 public:
  void init(hal::EventSink* sink) {
    sink_ = sink;
    line_.assign(capacity::kMaxEventBytes, 0);
    w_ = std::make_unique<events::JsonWriter>(line_.data(), line_.size());
    faults_.fill(0);
    seq_ = 0;
  }
  // Writes one event of the schema (events/loop_events.hpp).
  template <class Event>
  bool emit(const Event& e) {
    events::write_event(*w_, seq_, e);
    return send();
  }
  // The writer, for an event written in place (step, stats): clear it, write it, then send().
  events::JsonWriter& writer() { return *w_; }
  bool send() {
    if (w_->overflowed() || !sink_->write_line(w_->view())) {
      ++faults_[static_cast<std::size_t>(Fault::kEventLost)];
      return false;
    }
    ++seq_;
    return true;
  }
  // Counts the fault and writes its event.
  void fault(Fault kind, const char* status, const char* message, std::uint64_t cycle, std::int64_t t_us) {
    ++faults_[static_cast<std::size_t>(kind)];
    events::FaultEvent e;
    e.cycle = cycle;
    e.t_us = t_us;
    e.fault = kFaultNames[static_cast<std::size_t>(kind)];
    e.status = status;
    e.message = message;
    emit(e);
  }
  // A buffer for a fault's message (snprintf into it, then fault()).
  char* message() { return message_; }
  static constexpr std::size_t kMessageBytes = capacity::kMaxMessageBytes;

  long long seq() const { return seq_; }
  std::uint64_t count(Fault f) const { return faults_[static_cast<std::size_t>(f)]; }
  const std::array<std::uint64_t, static_cast<std::size_t>(Fault::kCount)>& counts() const { return faults_; }
  std::uint64_t total() const {
    std::uint64_t n = 0;
    for (auto f : faults_) n += f;
    return n;
  }
  void flush() { sink_->flush(); }
  // Lines the sink took but dropped by design (a datagram sink whose receiver could not take them).
  std::uint64_t dropped() const { return sink_ ? sink_->dropped() : 0; }

 private:
  hal::EventSink* sink_ = nullptr;
  std::vector<char> line_;
  std::unique_ptr<events::JsonWriter> w_;
  long long seq_ = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(Fault::kCount)> faults_{};
  char message_[capacity::kMaxMessageBytes] = {};
};

}  // namespace taskrec::loop
