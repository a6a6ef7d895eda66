#pragma once
// Numbers in error messages, as an ostream writes them with the given significant digits.
#include <sstream>
#include <string>

namespace rheo {

inline std::string formatNumber(double v, int significantDigits = 6) {
  std::ostringstream out;
  out.precision(significantDigits);
  out << v;
  return out.str();
}

}  // namespace rheo
