// taskrec-dbn: see tools/dbn/dbn_cli.hpp and the README.
#include <iostream>
#include <string>
#include <vector>

#include "tools/dbn/dbn_cli.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    return taskrec::tools::dbn_main(args, std::cin, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "taskrec-dbn: " << e.what() << "\n";
    return 1;
  }
}
