#pragma once
// Status values of algo/: faults are values that callers count and report, never exceptions.
#include <cstdint>

namespace taskrec {

enum class Status : std::uint8_t {
  kOk = 0,
  kCapacityExceeded,  // a model or input larger than a bound in algo/capacity.hpp
  kInvalidArgument,   // sizes that do not match the model, an index out of range, a negative probability
  kNotNormalised,     // a distribution that does not sum to one within tolerance
  kInconsistent,      // evidence that no state of the model can explain (probability below the floor)
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kCapacityExceeded: return "capacity exceeded";
    case Status::kInvalidArgument: return "invalid argument";
    case Status::kNotNormalised: return "not normalised";
    case Status::kInconsistent: return "inconsistent";
  }
  return "unknown status";
}

}  // namespace taskrec
