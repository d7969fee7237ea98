#pragma once

#include <cmath>
#include <initializer_list>

namespace shipauto {

// True when every value is finite (no NaN, no ±inf): the first check on any sample.
inline bool all_finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace shipauto
