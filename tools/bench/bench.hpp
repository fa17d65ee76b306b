#pragma once
// taskrec-bench: the one home of every benchmark, a suite each. Figures, never pass/fail: targets are
// compared in docs/, not asserted.
#include <string>
#include <vector>

namespace taskrec::bench {

struct Options {
  bool json = false;
  double seconds = 0.25;  // measuring time per case
  std::string model;      // the paper's model file
};

int run_dbn(const Options& options);
int run_loop(const Options& options);
int run_objects(const Options& options);
int run_hmm(const Options& options);
int run_skeleton(const Options& options);

}  // namespace taskrec::bench
