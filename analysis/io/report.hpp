#pragma once
// report.html: what a run did, for a browser, built from its summary.json. Self-contained (the
// charts are inline SVG; no script, no style sheet or font from elsewhere), so it opens by
// double-click and can be mailed: the scene and its status, the bodies, Newton's iterations
// and residual histories, the reactions, each contact pair's force and active count with its
// pressure profile beside the closed form where the scene asks for one, the errors, the phase
// timers with the peak memory, and links to the series and files of the folder.

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace mortise {

struct ReportFigure {
  std::string file; ///< the SVG file of the folder it comes from (named under the figure)
  std::string svg;  ///< its text (an XML declaration at the start is dropped)
};

/// The HTML text of the report of the run summarized by `summary` (summary.json's content),
/// with `figures` (the charts the run wrote) inline and a link to each of `files`.
std::string html_report(const nlohmann::ordered_json& summary,
                        const std::vector<ReportFigure>& figures,
                        const std::vector<std::string>& files);

} // namespace mortise
