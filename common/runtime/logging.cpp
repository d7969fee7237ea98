#include "common/runtime/logging.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

namespace shipauto::runtime {

void setup_logging(const std::string& service_name, const std::string& level) {
  auto logger = spdlog::stderr_logger_mt(service_name);
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e [%n] [%l] %v");
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::flush_on(spdlog::level::trace);
}

bool RateLimiter::count() {
  ++total_;
  const auto now = std::chrono::steady_clock::now();
  if (!logged_once_ || now - last_ >= period_) {
    logged_once_ = true;
    last_ = now;
    suppressed_ = suppressed_since_last_;
    suppressed_since_last_ = 0;
    return true;
  }
  ++suppressed_since_last_;
  return false;
}

}  // namespace shipauto::runtime
