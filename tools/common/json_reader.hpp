#pragma once
// A small JSON reader for the tools' inputs (soft evidence lines, event files). Host-side: allocates
// and throws JsonError with the column of the problem.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace taskrec::tools {

struct JsonError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct JsonValue {
  // Defaulted in json_reader.cpp, where JsonValue is complete (`object` holds pairs with a JsonValue
  // inside, which clang's libstdc++ checks refuse to instantiate while the class is incomplete).
  JsonValue();
  JsonValue(const JsonValue&);
  JsonValue(JsonValue&&) noexcept;
  JsonValue& operator=(const JsonValue&);
  JsonValue& operator=(JsonValue&&) noexcept;
  ~JsonValue();

  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<JsonValue> array;
  std::vector<std::pair<std::string, JsonValue>> object;  // in document order

  bool is_object() const { return kind == Kind::kObject; }
  bool is_number() const { return kind == Kind::kNumber; }
  bool is_string() const { return kind == Kind::kString; }
  bool is_array() const { return kind == Kind::kArray; }
  const JsonValue* find(const std::string& key) const;
  // Member access that throws JsonError naming the key when it is missing.
  const JsonValue& at(const std::string& key) const;
};

// Parses one complete JSON text; throws JsonError("column N: what").
JsonValue parse_json(const std::string& text);

}  // namespace taskrec::tools
