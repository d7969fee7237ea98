#include "common/runtime/service_main.hpp"
#include "services/recorder/config.hpp"
#include "services/recorder/node.hpp"

int main(int argc, char** argv) {
  using namespace shipauto;
  return runtime::service_main<recorder::RecorderConfig, recorder::RecorderNode>(
      argc, argv, {"shipauto-recorder", "Records DDS topics byte-exact (raw CDR) into an SQLite file"},
      recorder::load_recorder_config);
}
