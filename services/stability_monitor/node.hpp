#pragma once

#include <optional>

#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/StabilityStatusPubSubTypes.h"
#include "shipauto_idl/WaveEstimatePubSubTypes.h"
#include "common/core/time.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/writer.hpp"
#include "common/runtime/logging.hpp"
#include "common/runtime/run_loop.hpp"
#include "common/runtime/service_node.hpp"
#include "services/stability_monitor/config.hpp"

namespace shipauto::stability_monitor {

// Freshness of one input: stale until the first sample, and again from a missed
// requested DEADLINE until the next sample.
struct InputFreshness {
  bool received = false;
  std::uint64_t deadline_missed_seen = 0;  // the reader's count at the last sample
  bool fresh(std::uint64_t deadline_missed_now) const {
    return received && deadline_missed_now == deadline_missed_seen;
  }
};

// Assesses the restoring moment on the estimated wave at the ship's heel and publishes
// StabilityStatus at the configured rate.
class StabilityMonitorNode : public runtime::ServiceNode {
 public:
  StabilityMonitorNode(const StabilityMonitorConfig& config, runtime::RunLoop& loop);

  void on_wake() override;
  void on_tick() override;
  std::chrono::nanoseconds tick_period() const override;
  std::string status() const override;

 private:
  void on_wave(const shipauto::WaveEstimate& s);
  void on_own_ship(const shipauto::OwnShipState& s);
  void drop(const std::string& what);

  StabilityMonitorConfig config_;
  dds::Participant participant_;
  dds::Reader<shipauto::WaveEstimatePubSubType> wave_reader_;
  dds::Reader<shipauto::OwnShipStatePubSubType> own_reader_;
  dds::Writer<shipauto::StabilityStatusPubSubType> status_writer_;

  std::optional<shipauto::WaveEstimate> wave_;
  std::optional<shipauto::OwnShipState> own_;
  InputFreshness wave_fresh_, own_fresh_;
  runtime::RateLimiter dropped_;
  shipauto::StabilityStatus last_;
  bool last_fresh_ = true;
};

}  // namespace shipauto::stability_monitor
