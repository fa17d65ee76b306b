#pragma once
// `taskrec-dbn`: the task DBN on the command line. The whole program is this function, so the tests run
// it in-process with their own streams.
#include <iosfwd>
#include <string>
#include <vector>

namespace taskrec::tools {

// Exit status: 0 success, 2 bad usage or bad input (the message names the file and line), 1 a failure
// to write output.
int dbn_main(const std::vector<std::string>& args, std::istream& in, std::ostream& out, std::ostream& err);

}  // namespace taskrec::tools
