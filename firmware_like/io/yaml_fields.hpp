#pragma once
// Typed, range-checked fields of a parsed YAML document, each error "<file>:<line>: <what>" naming the
// field. Unknown keys are refused (a misspelt key must not silently keep its default). Start-up code:
// allocates, never throws.
#include <cstdint>
#include <initializer_list>
#include <string>

#include "firmware_like/io/yaml_lite.hpp"

namespace taskrec::io {

// A YAML scalar as a finite number: all of it, so a NUL byte inside or trailing characters are refused
// (a NUL is reported as such), as are NaN and values beyond a double (or a 64-bit integer when `integer`).
// On false, `why` is "found `SCALAR`" (a bounded excerpt) and what is wrong with it.
bool scalar_to_number(const std::string& scalar, bool integer, double& out, std::string& why);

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
