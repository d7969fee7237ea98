#include "common/runtime/service_main.hpp"
#include "services/web/config.hpp"
#include "services/web/node.hpp"

int main(int argc, char** argv) {
  using namespace shipauto;
  return runtime::service_main<web::WebConfig, web::WebNode>(
      argc, argv, {"shipauto-web", "The bridge display: a read-only web page of stability, waves and the return plan"},
      web::load_web_config);
}
