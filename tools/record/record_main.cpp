// taskrec-record --kinect N --out DIR [--frames N] [--config FILE]: records a hardware session for later
// replay (`taskrec --replay DIR`): the Kinect's frames in fakenect's format, plus the skeleton stream when
// the configuration gives one. The loop is the runtime's own (grab, check, skeleton, record stages), so a
// recording has exactly the faults and timing a live run would have; progress on the terminal, Ctrl-C ends
// it cleanly.
#include <iostream>
#include <string>
#include <vector>

#include "firmware_like/alloc_counter.hpp"
#include "firmware_like/app/taskrec_app.hpp"

namespace {

const char* kUsage =
    "usage: taskrec-record --kinect N --out DIR [--frames N] [--config FILE] [--overwrite] [--quiet]\n"
    "  --kinect N     libfreenect's device index of the Kinect to record\n"
    "  --out DIR      the recording folder (fakenect format: INDEX.txt, d-*.pgm, r-*.ppm, skeleton.txt)\n"
    "  --frames N     stop after N cycles (default: until Ctrl-C)\n"
    "  --config FILE  the runtime configuration (default config/runtime.yaml)\n"
    "  --overwrite    replace a recording already in DIR (refused without it)\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args = {"--hal", "kinect", "--progress"};
  bool have_kinect = false, have_out = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    const bool takes_value = a == "--kinect" || a == "--out" || a == "--frames" || a == "--config";
    if (!takes_value && a != "--quiet" && a != "--overwrite") {
      std::cerr << "taskrec-record: unknown option `" << a << "`\n" << kUsage;
      return 2;
    }
    if (takes_value && k + 1 >= argc) {
      std::cerr << "taskrec-record: " << a << " needs a value\n";
      return 2;
    }
    if (a == "--kinect") {
      args.insert(args.end(), {"--device", argv[++k]});
      have_kinect = true;
    } else if (a == "--out") {
      args.insert(args.end(), {"--record", argv[++k]});
      have_out = true;
    } else if (a == "--quiet" || a == "--overwrite") {
      args.push_back(a);
    } else {
      args.insert(args.end(), {a, argv[++k]});
    }
  }
  if (!have_kinect || !have_out) {
    std::cerr << "taskrec-record: --kinect N and --out DIR are required\n" << kUsage;
    return 2;
  }
  return taskrec::app::run_taskrec(args, std::cout, std::cerr, &taskrec::allocation_count);
}
