// taskrec-bench SUITE [--json] [--seconds S] [--model FILE]
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "tools/bench/bench.hpp"
#include "tools/common/cli_args.hpp"

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

int main(int argc, char** argv) {
  const char* usage =
      "usage: taskrec-bench SUITE [--json] [--seconds S] [--model FILE]\n"
      "suites:\n"
      "  dbn   nanoseconds and allocations per filter step: the paper's model and synthetic models\n"
      "  loop  simulator render time per frame, loop cycle time (empty stage table, all stages), replay speed\n"
      "  hmm   microseconds and allocations per frame: eight gesture HMMs and the threshold model, one frame\n"
      "  objects  segmentation per frame (voxel, plane, clusters) and allocations on real Kinect frames\n"
      "  skeleton  depth-only skeleton: track() per frame and allocations, simulated and Skeltrack frames\n";
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
    std::cerr << usage;
    return argc < 2 ? 2 : 0;
  }
  taskrec::bench::Options o;
  o.model = std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml";
  for (int k = 2; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--json") {
      o.json = true;
    } else if (a == "--seconds" && k + 1 < argc) {
      try {
        o.seconds = taskrec::tools::real_option(a, argv[++k], 0.01, 86400, "seconds per case in [0.01, 86400]");
      } catch (const taskrec::tools::UsageError& e) {
        std::cerr << "taskrec-bench: " << e.what() << "\n";
        return taskrec::tools::kExitBadInput;
      }
    } else if (a == "--model" && k + 1 < argc) {
      o.model = argv[++k];
    } else {
      std::cerr << "taskrec-bench: unknown option `" << a << "`\n" << usage;
      return 2;
    }
  }
  const std::string suite = argv[1];
  try {
    if (suite == "dbn") return taskrec::bench::run_dbn(o);
    if (suite == "loop") return taskrec::bench::run_loop(o);
    if (suite == "objects") return taskrec::bench::run_objects(o);
    if (suite == "hmm") return taskrec::bench::run_hmm(o);
    if (suite == "skeleton") return taskrec::bench::run_skeleton(o);
  } catch (const std::exception& e) {
    std::cerr << "taskrec-bench: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "taskrec-bench: unknown suite `" << suite << "`\n" << usage;
  return 2;
}
