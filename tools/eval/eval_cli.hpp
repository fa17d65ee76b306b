#pragma once
// The corpus subcommands of `taskrec-dbn`: import, train and eval (docs/real-data.md). `args[0]` is the
// subcommand. Exit status 0, 2 on bad input or usage (the message names the file, line and problem),
// 1 when the output cannot be written.
#include <iosfwd>
#include <string>
#include <vector>

namespace taskrec::tools {

bool is_corpus_command(const std::string& command);
int corpus_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

extern const char* kCorpusUsage;

}  // namespace taskrec::tools
