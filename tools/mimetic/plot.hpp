#pragma once
// PNG plots through gnuplot (installed by tools/setup-deps.sh). A missing gnuplot is a warning,
// not an error: the CSV holds the same data.
#include <string>
#include <vector>

namespace mimetic::cli {

/// Plots <marker>_target_{x,y,z}_m (dashed) and <marker>_robot_{x,y,z}_m (solid) of `csv`
/// against time, one panel per axis, into `png`. Returns false (and says why on stderr) when
/// gnuplot is unavailable or fails.
bool plotMarkerTracking(const std::string& csv, const std::string& marker, const std::string& png,
                        const std::string& title);

/// One curve: a CSV column against the x column, with its legend title and gnuplot style
/// ("lines", "lines dt 2", ...).
struct Curve {
  std::string column, title, style = "lines";
};
/// One panel of stacked plots: a y label and its curves.
struct Panel {
  std::string ylabel;
  std::vector<Curve> curves;
};

/// Plots `panels` (stacked, sharing the x column `x` labelled `xlabel`) of `csv` into `png`.
/// Returns false (and says why on stderr) when gnuplot is unavailable or fails.
bool plotPanels(const std::string& csv, const std::string& png, const std::string& title,
                const std::string& x, const std::string& xlabel, const std::vector<Panel>& panels);

}  // namespace mimetic::cli
