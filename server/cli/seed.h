// `hevcal seed`: the demo content the product defines itself (no copied data). Each step
// must be idempotent: it stores documents through the service layer
// (server/service/catalog.h), which answers "already stored" for the same content, so
// running seed again changes nothing.
//
// To add content (the synthetic demo vehicle, built-in modal cycles, ...), write a function
//   Status SeedFoo(service::Catalog& catalog, storage::Database& db, std::string_view created_by);
// in its own file and add one line {"foo", SeedFoo} to the table in seed.cc.
//
// Free functions; thread-compatible.
#ifndef HEVCAL_SERVER_CLI_SEED_H_
#define HEVCAL_SERVER_CLI_SEED_H_

#include <span>
#include <string_view>

#include "core/status.h"
#include "server/service/catalog.h"
#include "server/storage/database.h"

namespace hevcal::cli {

struct SeedStep {
  std::string_view name;
  Status (*run)(service::Catalog& catalog, storage::Database& db, std::string_view created_by);
};

// The steps, in order.
std::span<const SeedStep> SeedSteps();

// Runs every step in one write transaction (all or nothing); created_by is "seed".
Status RunSeedSteps(storage::Database& db);

}  // namespace hevcal::cli

#endif  // HEVCAL_SERVER_CLI_SEED_H_
