#include "services/cli/text_format.hpp"

#include <iomanip>
#include <sstream>

namespace shipauto::cli {

std::string num15(double v) {
  std::ostringstream os;
  os << std::setprecision(15) << v;
  return os.str();
}

std::string bad_value(const char* option, const std::string& rule, double got) {
  return std::string(option) + ": " + rule + ", got " + num15(got);
}

}  // namespace shipauto::cli
