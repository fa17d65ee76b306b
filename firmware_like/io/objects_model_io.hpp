#pragma once
// config/objects_svm.yaml: the recogniser's model (class names, descriptor settings, standardisation, SVM
// support vectors and coefficients, Platt parameters, centre offsets). Start-up code: it allocates and
// returns errors as values naming the file and line; it throws nothing. The loop's init() calls
// load_objects_model() and then ObjectRecognizer::configure().
#include <string>

#include "algo/objects/recognizer.hpp"

namespace taskrec::io {

bool load_objects_model(const std::string& path, objects::ObjectModel& model, std::string& error);
// Writes the model with `comment` (lines without '#', which are added) at the top.
bool write_objects_model(const std::string& path, const objects::ObjectModel& model, const std::string& comment,
                         std::string& error);

}  // namespace taskrec::io
