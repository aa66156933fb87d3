// The running median of a stream of positive numbers (a run's accepted step sizes) in constant
// memory, for the runaway guard's crawl criterion (driver/runaway_guard.hpp). The values are
// counted in logarithmic bins of 1/100 decade from 1e-30 to 1e10: the median is known to within
// one bin, a factor 10^0.01 = 1.023, which is far finer than the criterion's threshold (1e-3 of
// the median by default). The counts are exact integers, so the median after n values does not
// depend on how the stream was split between a run and its resume (state() / restore()).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace molsph {

class LogBinnedMedian {
 public:
  static constexpr int kBinsPerDecade = 100;
  static constexpr int kLowestDecade = -30, kHighestDecade = 10;
  static constexpr int kBins = (kHighestDecade - kLowestDecade) * kBinsPerDecade;

  LogBinnedMedian() : counts_(kBins, 0) {}

  /// Counts a value; non-positive or non-finite values are not steps and are ignored, values
  /// outside the binned range go to the end bins.
  void add(double value) {
    if (!(value > 0.0) || !std::isfinite(value)) return;
    const int b = bin(value);
    ++counts_[static_cast<std::size_t>(b)];
    lo_ = std::min(lo_, b);
    hi_ = std::max(hi_, b);
    ++count_;
  }

  [[nodiscard]] std::int64_t count() const { return count_; }

  /// The geometric centre of the bin that holds the median (the ceil(n/2)-th smallest value);
  /// 0 before the first value.
  [[nodiscard]] double median() const {
    if (count_ == 0) return 0.0;
    const std::int64_t rank = (count_ + 1) / 2;
    std::int64_t below = 0;
    for (int b = lo_; b <= hi_; ++b) {
      below += counts_[static_cast<std::size_t>(b)];
      if (below >= rank) return centre(b);
    }
    return centre(hi_);
  }

  /// The non-empty bins as (bin, count) pairs, flattened, for a checkpoint.
  [[nodiscard]] std::vector<double> state() const {
    std::vector<double> s;
    for (int b = count_ ? lo_ : 0; count_ && b <= hi_; ++b)
      if (const auto c = counts_[static_cast<std::size_t>(b)]) {
        s.push_back(b);
        s.push_back(static_cast<double>(c));
      }
    return s;
  }

  /// Takes a vector state() gave; returns false (and changes nothing) if it cannot be one.
  bool restore(const std::vector<double>& s) {
    if (s.size() % 2 != 0) return false;
    LogBinnedMedian r;
    for (std::size_t k = 0; k < s.size(); k += 2) {
      const double b = s[k], c = s[k + 1];
      if (!(b >= 0 && b < kBins && b == std::floor(b) && c >= 1 && c <= 9.0e15 && c == std::floor(c))) return false;
      const int bi = static_cast<int>(b);
      r.counts_[static_cast<std::size_t>(bi)] += static_cast<std::int64_t>(c);
      r.lo_ = std::min(r.lo_, bi);
      r.hi_ = std::max(r.hi_, bi);
      r.count_ += static_cast<std::int64_t>(c);
    }
    *this = std::move(r);
    return true;
  }

 private:
  static int bin(double value) {
    const double b = std::floor((std::log10(value) - kLowestDecade) * kBinsPerDecade);
    return static_cast<int>(std::clamp(b, 0.0, static_cast<double>(kBins - 1)));
  }
  static double centre(int b) { return std::pow(10.0, kLowestDecade + (b + 0.5) / kBinsPerDecade); }

  std::vector<std::int64_t> counts_;
  int lo_ = kBins, hi_ = -1;
  std::int64_t count_ = 0;
};

}  // namespace molsph
