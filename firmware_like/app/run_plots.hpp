#pragma once
// The plots of a finished run (taskrec --out DIR): the taskrec-plot executable built next to taskrec, run
// once after the loop as a process, so that the runtime binary links nothing of tools/ (the plots, the
// JSON reader, the corpus importers, zlib).
#include <string>
#include <vector>

namespace taskrec::app {

// Writes the plots of `events_path` into `out_dir`; false with `error` naming the file and line.
// The plotting tool's path: taskrec-plot in the running executable's folder.
std::string plot_tool();

bool write_plots(const std::string& events_path, const std::string& out_dir, std::vector<std::string>& written,
                 std::string& error);

}  // namespace taskrec::app
