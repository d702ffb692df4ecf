// A number in the analysis report's words (report.cpp, report_plots.cpp): "nan" for a value that is not finite,
// else `prec` significant digits.
#pragma once

#include <string>

namespace rwtacho::analysis {

std::string reportNumber(double v, int prec = 4);

}  // namespace rwtacho::analysis
