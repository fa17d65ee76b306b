// build/bin/taskrec: the runtime. See `taskrec --help` and docs/loop.md.
#include <iostream>
#include <string>
#include <vector>

#include "firmware_like/alloc_counter.hpp"
#include "firmware_like/app/taskrec_app.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return taskrec::app::run_taskrec(args, std::cout, std::cerr, &taskrec::allocation_count);
}
