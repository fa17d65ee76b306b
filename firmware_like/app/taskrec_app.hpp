#pragma once
// The `taskrec` binary: picks the HAL backends from the command line (--hal sim|kinect|replay), reads the
// configuration, runs the loop and prints a short summary. Testable: arguments and streams in, exit code out.
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace taskrec::app {

struct AppOptions {
  std::string hal = "sim";
  std::string config;
  std::string scenario;
  std::string replay;
  std::string record;
  bool overwrite = false;  // --overwrite: --record may replace an existing recording
  std::string events;      // "" none, "-" stdout, udp://HOST:PORT or unix:PATH (datagrams), else a file
  bool events_remote = false;  // --events-remote: a udp:// destination off this machine is allowed
  unsigned long long frames = 0;
  bool fast = false;
  bool realtime = false;   // --realtime: the config's `realtime:` section, enabled (firmware_like/app/realtime.hpp)
  bool quiet = false;      // no summary
  bool budget_report = false;  // --budget-report: each stage's p99 as a share of the period in the summary
  std::string out;         // --out DIR: events.jsonl (unless --events) and the plots there
  bool view = false;       // --view: the live window
  std::string snapshot;    // --snapshot DIR: the view as PNG files
  std::uint32_t snapshot_every = 30;
  int device = -1;         // --device N: libfreenect's device index, overriding the config's
  bool progress = false;   // --progress: frames and faults on stderr once a second of stream
};

// 0 success, 2 bad arguments or configuration (the message names the file, line or option), 1 a runtime
// failure that stopped the run (cannot write events).
int run_taskrec(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                std::size_t (*allocation_count)());

const char* usage();

}  // namespace taskrec::app
