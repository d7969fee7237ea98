#pragma once

#include <chrono>
#include <string>

namespace shipauto::runtime {

// What the run loop drives in every service. A node owns its DDS readers and writers,
// converts samples to and from the pure model, and nothing else.
class ServiceNode {
 public:
  virtual ~ServiceNode() = default;
  // Samples or events arrived: take and process them (loop thread).
  virtual void on_wake() = 0;
  // Periodic work at tick_period() (loop thread).
  virtual void on_tick() = 0;
  virtual std::chrono::nanoseconds tick_period() const = 0;
  // Before the DDS entities are deleted: flush, log totals.
  virtual void on_stop() {}
  // One line an operator can read: what the service is doing and its counters.
  virtual std::string status() const = 0;
};

}  // namespace shipauto::runtime
