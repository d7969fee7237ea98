#pragma once

#include <memory>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/nmea/problem.hpp"
#include "common/runtime/drop_counter.hpp"
#include "common/runtime/run_loop.hpp"
#include "common/runtime/service_node.hpp"
#include "services/alerts/config.hpp"
#include "services/alerts/core/alerts.hpp"
#include "services/alerts/udp.hpp"
#include "shipauto_idl/StabilityStatusPubSubTypes.h"

namespace shipauto::alerts {

// Reads StabilityStatus (and its writer's liveliness), keeps the alerts (core/alerts.hpp) and
// sends their IEC 61162-1 sentences over UDP; takes ACK / ACN back on its listening port.
class AlertsNode : public runtime::ServiceNode {
 public:
  AlertsNode(const AlertsConfig& config, runtime::RunLoop& loop);

  void on_wake() override;
  void on_tick() override;
  std::chrono::nanoseconds tick_period() const override;
  void on_stop() override;
  std::string status() const override;

 private:
  void send_due();
  void receive();

  AlertsConfig config_;
  dds::Participant participant_;
  dds::Reader<shipauto::StabilityStatusPubSubType> status_reader_;
  AlertManager manager_;
  UdpSender sender_;
  std::unique_ptr<UdpReceiver> receiver_;
  runtime::DropCounter dropped_;  // StabilityStatus samples not used, by reason
  nmea::RejectCounts rejected_;   // received lines that are not valid sentences
  std::uint64_t statuses_ = 0, send_failures_ = 0, datagrams_ = 0, line_count_ = 0;
  int last_level_ = -1;
};

}  // namespace shipauto::alerts
