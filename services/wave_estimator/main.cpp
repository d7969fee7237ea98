#include "common/runtime/service_main.hpp"
#include "services/wave_estimator/config.hpp"
#include "services/wave_estimator/node.hpp"

int main(int argc, char** argv) {
  using namespace shipauto;
  return runtime::service_main<wave_estimator::WaveEstimatorConfig, wave_estimator::WaveEstimatorNode>(
      argc, argv,
      {"shipauto-wave-estimator", "Estimates the regular wave (A, lambda, heading, phase) from hull wave sensors"},
      wave_estimator::load_wave_estimator_config);
}
