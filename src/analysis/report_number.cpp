#include "report_number.hpp"

#include <cmath>
#include <sstream>

namespace rwtacho::analysis {

std::string reportNumber(double v, int prec) {
  if (!std::isfinite(v)) {
    return "nan";
  }
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

}  // namespace rwtacho::analysis
