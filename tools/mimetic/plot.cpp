#include "plot.hpp"

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "atomic_file.hpp"

namespace mimetic::cli {

bool plotMarkerTracking(const std::string& csv, const std::string& marker, const std::string& png,
                        const std::string& title) {
  std::vector<Panel> panels;
  for (const char* a : {"x", "y", "z"}) {
    panels.push_back({std::string(a) + " [m]",
                      {{marker + "_target_" + a + "_m", "measured (target)", "lines dt 2"},
                       {marker + "_robot_" + a + "_m", "robot", "lines"}}});
  }
  return plotPanels(csv, png, title, "time_s", "time [s]", panels);
}

bool plotPanels(const std::string& csv, const std::string& png, const std::string& title,
                const std::string& x, const std::string& xlabel, const std::vector<Panel>& panels) {
  const std::string script = png + ".gp";
  std::string gp;
  const int height = 300 * static_cast<int>(panels.size()) + 60;
  gp += "set datafile separator ','\nset terminal pngcairo size 900," + std::to_string(height) +
        " noenhanced\n";
  gp += "set output '" + png + "'\nset multiplot layout " + std::to_string(panels.size()) +
        ",1 title '" + title + "'\n";
  gp += "set key outside right\nset grid\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    gp += "set ylabel '" + panels[i].ylabel + "'\n";
    if (i + 1 == panels.size()) gp += "set xlabel '" + xlabel + "'\n";
    gp += "plot ";
    for (std::size_t c = 0; c < panels[i].curves.size(); ++c) {
      const Curve& curve = panels[i].curves[c];
      gp += (c == 0 ? "'" + csv + "'" : std::string("''")) + " using '" + x + "':'" + curve.column +
            "' with " + curve.style + " lw 2 title '" + curve.title + "'";
      gp += c + 1 < panels[i].curves.size() ? ", " : "\n";
    }
  }
  gp += "unset multiplot\n";
  writeFileAtomically(script, gp);
  const std::string command = "gnuplot '" + script + "' 2>&1";
  const int status = std::system(command.c_str());
  std::remove(script.c_str());
  if (status != 0) {
    std::fprintf(stderr, "mimetic: warning: gnuplot failed or is missing; no %s\n", png.c_str());
    return false;
  }
  return true;
}

}  // namespace mimetic::cli
