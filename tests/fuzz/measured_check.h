// What the measured-file fuzz targets check of a decoded run: every series is what
// core/measured_run.h promises the metrics code (strictly increasing time, finite SI
// values, one value per time).
#ifndef HEVCAL_TESTS_FUZZ_MEASURED_CHECK_H_
#define HEVCAL_TESTS_FUZZ_MEASURED_CHECK_H_

#include <cmath>

#include "core/measured_run.h"
#include "tests/fuzz/fuzz_check.h"

namespace hevcal::fuzz {

inline void CheckMeasuredRun(const MeasuredRun& run) {
  for (const auto& series : run.series) {
    if (!series) continue;
    FUZZ_CHECK(series->time_s.size() == series->values.size());
    for (std::size_t i = 0; i < series->time_s.size(); ++i) {
      FUZZ_CHECK(std::isfinite(series->time_s[i]));
      FUZZ_CHECK(std::isfinite(series->values[i]));
      if (i > 0) FUZZ_CHECK(series->time_s[i] > series->time_s[i - 1]);
    }
  }
}

}  // namespace hevcal::fuzz

#endif  // HEVCAL_TESTS_FUZZ_MEASURED_CHECK_H_
