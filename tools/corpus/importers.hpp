#pragma once
// Importers from the real datasets' own formats (each dataset's README in ../shared/data) to the plain
// corpus (corpus.hpp). Each writes what it did, and everything it dropped by rule, to `report` (stderr in
// the tool) and throws CorpusError "<file>:<line>: <problem>" on bad input.
//
//   breakfast  SRC holds groundTruth/ or groundTruth.tar.gz (and optionally mapping.txt, which then lists
//              every allowed label). Frame labels -> segments; `SIL` segments dropped; one sequence per
//              (person, dish) session from the view whose file name sorts first; labels split into
//              (verb, object) by breakfast_label().
//   egtea      SRC holds action_annotation/raw_annotations/action_labels.csv (or is that file). Sessions
//              sorted by start time; task = the recipe of the session name, group = the participant; verb
//              and the first noun, normalised to corpus labels by egtea_label().
//   50salads   SRC holds groundTruth/ or groundTruth.tar.gz (mapping.txt optional as above). One task
//              `salad`; `action_start`/`action_end` (idle) dropped; labels split by salads_label().
//   epic       SRC holds rulstm_ek100/{training,validation}.csv and EPIC_100_{verb,noun}_classes.csv.
//              One sequence per video, task `kitchen` (EPIC has no task labels), group = the participant;
//              class keys as labels (`:` becomes `_`).
// In every format adjacent identical steps merge (the segmentation rule), counted in the report.
#include <iosfwd>
#include <string>
#include <utility>

#include "tools/corpus/corpus.hpp"

namespace taskrec::corpus {

// FORMAT is breakfast, egtea, 50salads or epic; anything else throws CorpusError.
Corpus import_dataset(const std::string& format, const std::string& src, std::ostream& report);

Corpus import_breakfast(const std::string& src, std::ostream& report);
Corpus import_egtea(const std::string& src, std::ostream& report);
Corpus import_50salads(const std::string& src, std::ostream& report);
Corpus import_epic(const std::string& src, std::ostream& report);

// (verb, object) of a Breakfast coarse label; ("", "") when it is not of a form the rules know. `SIL` is
// not a step and also gives ("", ""). The hand-mapped irregular labels are listed in docs/real-data.md.
std::pair<std::string, std::string> breakfast_label(const std::string& label);
// (verb, object) of a 50 Salads label: verb_object or verb_object_into/onto_target; ("", "") otherwise.
std::pair<std::string, std::string> salads_label(const std::string& label);
// A raw EGTEA verb or noun as a corpus label: lower case, every character outside [a-z0-9_.-] (spaces,
// `/`) becomes `_`, runs of `_` collapse: "Divide/Pull Apart" -> "divide_pull_apart".
std::string egtea_label(const std::string& raw);

// The sequence id that an importer gives the source file `name` (a split-list line such as
// `P03_cam01_P03_coffee.txt` -> `P03_coffee`, `rgb-01-1.txt` -> `rgb-01-1`); the name without its
// directory and `.txt` otherwise.
std::string sequence_id_for_source(const std::string& name);

}  // namespace taskrec::corpus
