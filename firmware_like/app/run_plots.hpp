#pragma once
// The plots of a finished run (taskrec --out DIR): taskrec-plot's code, called once after the loop. Kept
// behind this function so the app, built without exceptions, does not see the plotting code's throws.
#include <string>
#include <vector>

namespace taskrec::app {

// Writes the plots of `events_path` into `out_dir`; false with `error` naming the file and line.
bool write_plots(const std::string& events_path, const std::string& out_dir, std::vector<std::string>& written,
                 std::string& error);

}  // namespace taskrec::app
