// The bench's one statistic: the median of a set of timings (README: figures are medians).
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace agmap::bench {

// The middle value of v (the mean of the two middle ones for an even count); NaN when empty.
inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace agmap::bench
