#pragma once
// Time for the loop's logic. The simulator and the replay step a virtual clock (deterministic, as fast as
// the machine allows); with a Kinect it is the monotonic clock. Logic reads time only from here.
#include <cstdint>

namespace taskrec::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_us() const = 0;
  // Returns at `t_us` or later. A virtual clock jumps there at once.
  virtual void wait_until(std::int64_t t_us) = 0;
  // The stream's time jumped and the loop follows it: `t_us` is now, without waiting for it. A virtual
  // clock moves there (a paced one without sleeping through the gap); a real clock cannot and ignores it.
  virtual void resync(std::int64_t t_us) { (void)t_us; }
};

// A probe for measuring how long code takes (stage timings). Never feeds logic: figures only.
class PerfCounter {
 public:
  virtual ~PerfCounter() = default;
  virtual std::int64_t now_ns() const = 0;
};

}  // namespace taskrec::hal
