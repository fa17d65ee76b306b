#include <cstring>

#include "hal/ground_truth.hpp"

namespace taskrec::hal {

int gesture_from_name(const char* name) {
  for (std::size_t k = 0; k < kGestures; ++k) {
    if (std::strcmp(name, kGestureNames[k]) == 0) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace taskrec::hal
