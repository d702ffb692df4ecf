// The --report page: one self-contained HTML file a bench engineer opens in a browser. It holds
// the verdict, the comparison, where the model fails, the ranked candidates with their evidence,
// the fitted parameters with their uncertainty (beside the true ones when the log's origin knows
// them), and the error falling step by step. Charts are inline SVG; the page loads nothing
// (a Content-Security-Policy forbids it) and its one small script only marks the charts drawn.
#pragma once

#include <string>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/true_params.hpp"

namespace rwtacho::analysis {

/// The page as text.
std::string htmlReport(const AnalysisResult& r, const std::string& logName, const TrueEffects& truth);

/// Writes the page to `path`, replacing it only when complete (io/atomic_file.hpp). Returns ""
/// or an error.
std::string writeHtmlReport(const AnalysisResult& r, const std::string& logName, const TrueEffects& truth,
                            const std::string& path);

}  // namespace rwtacho::analysis
