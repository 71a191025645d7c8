#include "segments.hpp"

#include <algorithm>
#include <cmath>

namespace pneumo::identify::detail {

std::vector<Segment> MakeSegments(const std::vector<PreparedLog>& logs, double length_s) {
  std::vector<Segment> out;
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const PreparedLog& log = logs[l];
    const int intervals = static_cast<int>(log.n) - 1;
    const int max_len = std::max(2, static_cast<int>(std::lround(length_s / log.sample_time_s)));
    const std::size_t first_of_log = out.size();
    int i = 0;
    while (i < intervals) {
      int j = i;
      while (j < intervals && log.mode[j] == log.mode[i]) ++j;
      const int run = j - i;
      const int pieces = (run + max_len - 1) / max_len;
      for (int k = 0; k < pieces; ++k) {
        const int a = i + run * k / pieces, b = i + run * (k + 1) / pieces;
        out.push_back({l, a, b - a, log.mode[i], false, -1});
      }
      i = j;
    }
    for (std::size_t s = first_of_log; s + 1 < out.size(); ++s) out[s].next = int(s + 1);
    if (out.size() > first_of_log) out.back().measure_last = true;
  }
  return out;
}

}  // namespace pneumo::identify::detail
