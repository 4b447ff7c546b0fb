#include "haul/can/can_bus.h"

#include <algorithm>

#include "can_internal.h"
#include "transports.h"

namespace haul::can {

CanBusSpec ParseCanBusSpec(const std::string& spec) {
  const size_t colon = spec.find(':');
  CanBusSpec out = colon == std::string::npos
                       ? CanBusSpec{"socketcan", spec}
                       : CanBusSpec{spec.substr(0, colon), spec.substr(colon + 1)};
  if (out.transport != "socketcan" && out.transport != "unixbus") {
    throw CanError("CAN bus '" + spec + "': unknown transport '" + out.transport +
                   "' (expected socketcan:IFACE or unixbus:NAME)");
  }
  if (out.name.empty()) throw CanError("CAN bus '" + spec + "': empty interface or bus name");
  return out;
}

std::unique_ptr<CanBus> OpenCanBus(const std::string& spec, const CanBusOptions& options) {
  const CanBusSpec parsed = ParseCanBusSpec(spec);
  if (parsed.transport == "unixbus") return internal::OpenUnixBus(parsed.name, options);
  return internal::OpenSocketCan(parsed.name, options);
}

class MemoryCanHub::Endpoint final : public CanBus {
 public:
  Endpoint(MemoryCanHub* hub, const CanBusOptions& options) : hub_(hub), options_(options) {}
  ~Endpoint() override { hub_->Detach(this); }

  SendResult Send(const CanFrame& frame) override {
    {
      std::lock_guard<std::mutex> lock(hub_->mutex_);
      if (hub_->back_pressure_) {
        ++counters_.back_pressure;
        return SendResult::kBackPressure;
      }
    }
    hub_->Deliver(this, frame);
    ++counters_.sent;
    return SendResult::kOk;
  }

  using CanBus::Receive;
  ReceiveResult Receive(CanFrame* frame, int /*timeout_ms*/, ReceiveInfo* info) override {
    std::lock_guard<std::mutex> lock(hub_->mutex_);
    *info = ReceiveInfo{};
    const bool frame_waits = !queue_.empty();
    if (frame_waits) {
      *frame = queue_.front().first;
      info->arrival_ns = queue_.front().second;
      queue_.pop_front();
      ++counters_.received;
    }
    if (queue_.empty()) caught_up_ns_ = internal::MonotonicNowNs();
    info->drained = caught_up_ns_ >= 0;
    info->drained_ns = caught_up_ns_;
    return frame_waits ? ReceiveResult::kFrame : ReceiveResult::kTimeout;
  }

  std::string Name() const override { return "memory"; }
  std::string InterfaceName() const override { return "memory"; }
  std::string last_error() const override { return ""; }
  CanBusCounters counters() const override { return counters_.Snapshot(); }

  // Called with the hub's mutex held.
  void Offer(const CanFrame& frame) {
    if (internal::Passes(frame, options_)) queue_.emplace_back(frame, internal::MonotonicNowNs());
  }

 private:
  MemoryCanHub* hub_;
  CanBusOptions options_;
  std::deque<std::pair<CanFrame, int64_t>> queue_;  // with the time each was queued
  int64_t caught_up_ns_ = -1;                       // ReceiveInfo::drained_ns
  internal::AtomicCounters counters_;
};

std::unique_ptr<CanBus> MemoryCanHub::Connect(const CanBusOptions& options) {
  auto endpoint = std::make_unique<Endpoint>(this, options);
  std::lock_guard<std::mutex> lock(mutex_);
  endpoints_.push_back(endpoint.get());
  return endpoint;
}

void MemoryCanHub::SetBackPressure(bool on) {
  std::lock_guard<std::mutex> lock(mutex_);
  back_pressure_ = on;
}

void MemoryCanHub::Deliver(const Endpoint* from, const CanFrame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Endpoint* e : endpoints_) {
    if (e != from) e->Offer(frame);
  }
}

void MemoryCanHub::Detach(const Endpoint* endpoint) {
  std::lock_guard<std::mutex> lock(mutex_);
  endpoints_.erase(std::remove(endpoints_.begin(), endpoints_.end(), endpoint), endpoints_.end());
}

}  // namespace haul::can
