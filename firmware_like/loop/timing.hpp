#pragma once
// Timing of a stage or of the whole cycle: count, max, mean, overruns against a budget, and percentiles
// from a histogram of 1 us bins allocated at init (exact to the microsecond up to kTimingHistogramBins).
#include <cstdint>
#include <vector>

#include "algo/capacity.hpp"

namespace taskrec::loop {

class TimingStats {
 public:
  void allocate(std::uint32_t budget_us) {
    bins_.assign(capacity::kTimingHistogramBins, 0);
    budget_us_ = budget_us;
    reset();
  }
  void reset() {
    for (auto& b : bins_) b = 0;
    count_ = overruns_ = 0;
    max_ns_ = sum_ns_ = 0;
  }
  // One sample in nanoseconds; returns true when it is an overrun.
  bool add(std::int64_t ns) {
    if (ns < 0) ns = 0;
    const auto us = static_cast<std::size_t>(ns / 1000);
    ++bins_[us < bins_.size() ? us : bins_.size() - 1];
    ++count_;
    sum_ns_ += ns;
    if (ns > max_ns_) max_ns_ = ns;
    const bool over = budget_us_ > 0 && ns > static_cast<std::int64_t>(budget_us_) * 1000;
    overruns_ += over;
    return over;
  }
  // In whole microseconds (the bin): the smallest v with at least p of the samples below v + 1 us.
  std::int64_t percentile(double p) const {
    if (count_ == 0) return 0;
    const auto need = static_cast<std::uint64_t>(p * static_cast<double>(count_) + 0.999999);
    std::uint64_t seen = 0;
    for (std::size_t k = 0; k < bins_.size(); ++k) {
      seen += bins_[k];
      if (seen >= need && seen > 0) return k + 1 == bins_.size() ? max_ns_ / 1000 : static_cast<std::int64_t>(k);
    }
    return max_ns_ / 1000;
  }
  std::uint64_t count() const { return count_; }
  std::uint64_t overruns() const { return overruns_; }
  double max_us() const { return static_cast<double>(max_ns_) * 1e-3; }
  std::int64_t sum_ns() const { return sum_ns_; }
  double mean_us() const { return count_ ? static_cast<double>(sum_ns_) * 1e-3 / static_cast<double>(count_) : 0.0; }
  std::uint32_t budget_us() const { return budget_us_; }

 private:
  std::vector<std::uint32_t> bins_;
  std::uint32_t budget_us_ = 0;
  std::uint64_t count_ = 0, overruns_ = 0;
  std::int64_t max_ns_ = 0, sum_ns_ = 0;
};

}  // namespace taskrec::loop
