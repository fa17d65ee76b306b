#include "firmware_like/app/run_plots.hpp"

#include "tools/plot/events_plot.hpp"

namespace taskrec::app {

bool write_plots(const std::string& events_path, const std::string& out_dir, std::vector<std::string>& written,
                 std::string& error) {
  try {
    written = tools::plot_events(events_path, out_dir).written;
    return true;
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
}

}  // namespace taskrec::app
