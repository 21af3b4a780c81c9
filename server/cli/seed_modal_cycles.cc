// Seed step "modal-cycles": the cycles hevcal defines from their published modal tables
// (core/modal_cycles.h: ece15, eudc, nedc), stored through the service layer's catalog so that seeding
// again changes nothing.
#include <string_view>

#include "core/modal_cycles.h"
#include "server/codec/model_json.h"
#include "server/service/catalog.h"
#include "server/storage/database.h"

namespace hevcal::cli {

Status SeedModalCycles(service::Catalog& catalog, storage::Database& db, std::string_view created_by) {
  for (const DriveCycle& cycle : BuiltInModalCycles()) {
    HEVCAL_RETURN_IF_ERROR(catalog.StoreCycle(db, cycle.name(), codec::CycleToJson(cycle), created_by).status());
  }
  return Status::Ok();
}

}  // namespace hevcal::cli
