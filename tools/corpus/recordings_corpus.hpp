#pragma once
// The task corpus of labelled recordings (labels.txt, docs/hal.md): one sequence per recording, its task the
// recording's, its steps the segments whose gesture is one of the DBN's actions (take, release, pour, cut)
// with their objects, in time order; the control gestures (rest, point, stop, start) are not steps. Tool
// code: allocates and throws.
#include <string>
#include <vector>

#include "tools/corpus/corpus.hpp"

namespace taskrec::corpus {

// Throws CorpusError with one line naming the file (and line): a folder that is not a recording, a recording
// without labels.txt, a bad label (read_labels()), a step gesture without an object, a recording with no
// step.
Corpus corpus_from_recordings(const std::vector<std::string>& dirs);

}  // namespace taskrec::corpus
