// Seed step "synthetic-demo": the synthetic P3 demo vehicle (core/synthetic_maps.h) and
// its three maps, stored through the service layer's catalog so that seeding again changes nothing.
#include <string_view>

#include "core/synthetic_maps.h"
#include "server/codec/model_json.h"
#include "server/service/catalog.h"
#include "server/storage/database.h"

namespace hevcal::cli {

Status SeedSyntheticDemo(service::Catalog& catalog, storage::Database& db, std::string_view created_by) {
  HEVCAL_ASSIGN_OR_RETURN(VehicleSpec spec, SyntheticDemoVehicle());
  const codec::Json body = codec::VehicleToJson(spec);
  HEVCAL_RETURN_IF_ERROR(catalog.StoreVehicle(db, spec.name, body, created_by).status());
  return Status::Ok();
}

}  // namespace hevcal::cli
