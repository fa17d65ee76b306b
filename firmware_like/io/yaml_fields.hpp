#pragma once
// Typed, range-checked fields of a parsed YAML document, each error "<file>:<line>: <what>" naming the
// field. Unknown keys are refused (a misspelt key must not silently keep its default). Start-up code:
// allocates, never throws.
#include <cstdint>
#include <initializer_list>
#include <string>

#include "firmware_like/io/yaml_lite.hpp"

namespace taskrec::io {

class YamlFields {
 public:
  YamlFields(const std::string& file, std::string& error) : file_(file), error_(error) {}

  bool fail(int line, const std::string& what);
  // `node` must be a mapping whose keys are all in `allowed`.
  bool mapping(const YamlNode& node, const std::string& what, std::initializer_list<const char*> allowed);
  bool number(const YamlNode& node, const std::string& field, double lo, double hi, double& out);
  bool integer(const YamlNode& node, const std::string& field, long long lo, long long hi, long long& out);
  bool text(const YamlNode& node, const std::string& field, std::string& out);
  // Optional members of a mapping: `out` is unchanged when the key is absent.
  bool number(const YamlNode* map, const char* key, double lo, double hi, double& out);
  bool number(const YamlNode* map, const char* key, double lo, double hi, float& out);
  bool integer(const YamlNode* map, const char* key, long long lo, long long hi, long long& out);
  template <typename Int>
  bool count(const YamlNode* map, const char* key, long long lo, long long hi, Int& out) {
    long long v = static_cast<long long>(out);
    if (!integer(map, key, lo, hi, v)) return false;
    out = static_cast<Int>(v);
    return true;
  }
  bool text(const YamlNode* map, const char* key, std::string& out);
  // A list of exactly `n` numbers.
  bool numbers(const YamlNode* map, const char* key, std::size_t n, double* out);

 private:
  const std::string& file_;
  std::string& error_;
};

}  // namespace taskrec::io
