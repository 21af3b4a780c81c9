// A database for the fuzz targets that need stored documents: a temporary file, migrated,
// holding the toy vehicle ("toy", its maps), a short cycle ("short") and a calibration
// ("cal", generated for the toy vehicle on a 3 × 3 grid), stored through one
// service::Catalog (FuzzCatalog(), which the targets use too). Made once per process.
#ifndef HEVCAL_TESTS_FUZZ_FUZZ_DATABASE_H_
#define HEVCAL_TESTS_FUZZ_FUZZ_DATABASE_H_

#include <string>

#include "server/service/catalog.h"
#include "server/storage/database.h"

namespace hevcal::fuzz {

// The folder holding the database (and anything else a target writes).
const std::string& FuzzDir();
// The database's path; FuzzDatabase() also makes the first connection.
std::string FuzzDatabasePath();
storage::Database& FuzzDatabase();
service::Catalog& FuzzCatalog();

}  // namespace hevcal::fuzz

#endif  // HEVCAL_TESTS_FUZZ_FUZZ_DATABASE_H_
