#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/core/sample_check.hpp"
#include "common/core/time.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/writer.hpp"
#include "common/runtime/drop_counter.hpp"
#include "common/runtime/logging.hpp"
#include "common/runtime/processing_time.hpp"
#include "common/runtime/run_loop.hpp"
#include "common/runtime/service_node.hpp"
#include "services/wave_estimator/config.hpp"
#include "services/wave_estimator/core/wave_estimator.hpp"
#include "services/wave_estimator/fit_worker.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/WaveElevationPubSubTypes.h"
#include "shipauto_idl/WaveEstimatePubSubTypes.h"

namespace shipauto::wave_estimator {

// Feeds WaveElevation samples of the configured sensors (and own ship's speed) to the
// estimator and publishes WaveEstimate at the configured rate; with
// estimator.publish_on_sample also one per accepted sample, from the latest fit.
class WaveEstimatorNode : public runtime::ServiceNode {
 public:
  WaveEstimatorNode(const WaveEstimatorConfig& config, runtime::RunLoop& loop);

  void on_wake() override;
  void on_tick() override;
  std::chrono::nanoseconds tick_period() const override;
  void on_stop() override;  // logs the dropped samples by reason
  std::string status() const override;

 private:
  void on_elevation(const shipauto::WaveElevation& sample, StampNs received_ns);
  void on_own_ship(const shipauto::OwnShipState& sample);
  void drop(const check::Rejection& why);
  // Input-driven mode: the latest fit carried to the accepted sample's stamp, written now.
  void publish_on_sample(StampNs sample_stamp_ns, StampNs received_ns);
  void write_estimate(const wave::Estimate& e, StampNs stamp_ns, StampNs source_stamp_ns);
  // A periodic estimate (from the fit worker, or "no sample yet"): status log, last_, written.
  void publish_fit(wave::Estimate e, StampNs now);
  double to_model_time(StampNs stamp) const { return ns_to_s(stamp - epoch_ns_); }

  WaveEstimatorConfig config_;
  wave::WaveEstimator estimator_;
  std::map<std::string, std::size_t> sensor_index_;
  dds::Participant participant_;
  dds::Reader<shipauto::WaveElevationPubSubType> elevation_reader_;
  dds::Reader<shipauto::OwnShipStatePubSubType> own_reader_;
  dds::Writer<shipauto::WaveEstimatePubSubType> estimate_writer_;

  StampNs epoch_ns_ = 0;  // model time 0 (the first sample), so doubles keep their precision
  bool have_epoch_ = false;
  StampNs newest_sample_ns_ = 0;
  std::optional<double> speed_mps_;
  std::uint64_t accepted_ = 0;
  runtime::DropCounter dropped_;
  std::vector<StampNs> last_stamp_ns_;  // per sensor: stamp of its last accepted sample (0: none)
  std::uint64_t elevation_rejected_since_accepted_ = 0;
  std::string last_elevation_rejection_;  // reason of the last rejected WaveElevation
  wave::Status last_status_ = wave::Status::kLost;
  wave::Estimate last_;
  StampNs last_fit_ns_ = 0;              // the time last_ (the latest fit) refers to
  std::uint64_t on_sample_written_ = 0;  // input-driven estimates written
  runtime::ProcessingTime processing_;   // input-driven: WaveElevation received -> estimate written
  std::uint64_t fits_skipped_ = 0;       // ticks that found the previous fit still running
  FitWorker fit_worker_;                 // last: its thread stops first
};

}  // namespace shipauto::wave_estimator
