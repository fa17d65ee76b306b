#pragma once
// The plain corpus: how real annotated activities (and users' own data) reach the task DBN.
//
// CSV, UTF-8, comma-separated, no quoting, header `sequence,task,group,action,object`, one row per step and
// the rows of a sequence contiguous and in time order:
//   sequence  the id of the sequence (unique; [A-Za-z0-9_.:/+-]);
//   task      the task label of the whole sequence (the same on every row of it);
//   group     the unit that must not be split between training and test (the person), same on every row;
//   action    the action label of the step; object: its object label, `none` where it has none.
// Labels are [A-Za-z0-9_.-], at most capacity::kMaxNameLength bytes; `unknown` and `nothing` are reserved.
// Reading applies the segmentation rule: a step equal to the one before it in the same sequence merges
// into it (counted in `merged`). The row `action=none, object=none` is the end marker `nothing`: allowed
// only as the last row of its sequence; a sequence made of that row alone is an empty sequence.
// Bad input throws CorpusError with "<file>:<line>: <problem>".
#include <cstddef>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace taskrec::corpus {

struct CorpusError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// An output that cannot be written (exit status 1, where bad input is 2).
struct OutputError : CorpusError {
  using CorpusError::CorpusError;
};

struct Step {
  std::string action;
  std::string object;  // `none`: no object
  bool operator==(const Step&) const = default;
};

struct Sequence {
  std::string id, task, group;
  std::vector<Step> steps;  // adjacent steps differ
  int line = 0;             // first row in the file it was read from (0: built in memory)
};

struct Corpus {
  std::string source;  // file name, for messages
  std::vector<Sequence> sequences;
  std::size_t rows = 0;    // data rows read
  std::size_t merged = 0;  // rows merged into the step before them by the segmentation rule

  std::size_t steps() const;
  std::vector<std::string> tasks() const;  // distinct, in order of first appearance
};

inline constexpr const char* kHeader = "sequence,task,group,action,object";

// Throws CorpusError on any problem; a missing file is one too.
Corpus read_corpus_file(const std::string& path);
Corpus read_corpus(std::istream& in, const std::string& name);

// Writes the format read_corpus() reads (an empty sequence as its end-marker row). Throws CorpusError when
// a sequence's fields are not valid corpus fields.
void write_corpus(std::ostream& out, const Corpus& corpus);
void write_corpus_file(const std::string& path, const Corpus& corpus);

// Appends `step` to `seq` unless it equals the last step (the segmentation rule); true when appended.
bool append_step(Sequence& seq, Step step);

// Field checks shared by readers and importers: empty string when fine, otherwise the problem.
std::string check_label(const std::string& label, const char* what);
std::string check_id(const std::string& id, const char* what);

}  // namespace taskrec::corpus
