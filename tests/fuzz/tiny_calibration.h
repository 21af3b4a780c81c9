// A small calibration document for fuzz targets that need one to work on (exports under a
// fuzzed label profile, fuzzed edits): a 4-gear 2-D schedule, 3 APP × 4 speed points, with
// a never-shift cell, as `hevcal generate` writes one.
#ifndef HEVCAL_TESTS_FUZZ_TINY_CALIBRATION_H_
#define HEVCAL_TESTS_FUZZ_TINY_CALIBRATION_H_

#include <string_view>

namespace hevcal::fuzz {

inline constexpr std::string_view kTinyCalibration = R"({"app_pct":[0.0,50.0,100.0],
 "downshift_kph":[[[19.85,19.85,19.85],[25.0,25.0,38.5],[29.0,29.0,61.9]]],
 "gear_map":[[[1,4,4,4],[1,4,4,4],[1,2,3,4]]],"gears":4,"kind":"shift_schedule",
 "params":{"app_pct":[0.0,50.0,100.0],"current_saturation_a":45.0,"hysteresis_kph":5.0,
  "soc_pct":[30.0,40.0],"soc_sigma_pct":2.5,"soc_target_pct":35.0,"speed_kph":[0.0,30.0,60.0,90.0],
  "weight_efficiency":0.5,"weight_power_loss":0.5},
 "soc_dependent":false,"soc_pct":[35.0],"source":{"vehicle":{"name":"tiny"}},
 "speed_kph":[0.0,30.0,60.0,90.0],
 "upshift_kph":[[[null,24.85,24.85],[30.0,30.0,43.5],[30.0,30.0,66.9]]]})";

}  // namespace hevcal::fuzz

#endif  // HEVCAL_TESTS_FUZZ_TINY_CALIBRATION_H_
