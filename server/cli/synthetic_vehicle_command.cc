// hevcal synthetic-vehicle [--preset demo|compact] --out VEHICLE.json
//
// Writes a vehicle JSON with inline maps built from a few physical parameters
// (core/synthetic_maps.h): "demo" is the synthetic demo vehicle on the 8L45 ratios,
// "compact" a vehicle unlike the demo in every component (6 speeds, a 1.6 L gasoline
// engine, a 60 kW motor, a 6.9 kWh pack), for checking that `hevcal calibrate` finds a
// calibration rather than remembering one. Exit 0 on success; 2 on a bad preset; 1 when
// the output cannot be written.
#include <iostream>

#include "core/synthetic_maps.h"
#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/cli/run_inputs.h"
#include "server/codec/model_json.h"

namespace hevcal::cli {

int RunSyntheticVehicle(const std::vector<std::string>& argv) {
  constexpr const char* kWhere = "hevcal synthetic-vehicle";
  auto args = Args::Parse(argv, {"preset", "out"});
  if (!args.ok()) return ReportError(args.status(), kWhere);
  auto out = args->Require("out");
  if (!out.ok()) return ReportError(out.status(), kWhere);
  const std::string preset = args->GetOr("preset", "compact");
  Result<VehicleSpec> spec = Status::InvalidArgument("--preset '" + preset + "' is not demo or compact");
  if (preset == "demo") spec = SyntheticDemoVehicle();
  if (preset == "compact") spec = SyntheticCompactVehicle();
  if (!spec.ok()) return ReportError(spec.status(), kWhere);
  const Status w = WriteTextFile(*out, codec::VehicleToJson(*spec).dump(1) + "\n");
  if (!w.ok()) return ReportError(w, kWhere);
  return kExitOk;
}

}  // namespace hevcal::cli
