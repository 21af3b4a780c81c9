// hevcal seed --db PATH
#include "server/cli/seed.h"

#include <iostream>
#include <vector>

#include "server/cli/args.h"
#include "server/cli/command.h"

namespace hevcal::cli {

// seed_synthetic_demo.cc, seed_modal_cycles.cc
Status SeedSyntheticDemo(service::Catalog& catalog, storage::Database& db, std::string_view created_by);
Status SeedModalCycles(service::Catalog& catalog, storage::Database& db, std::string_view created_by);

std::span<const SeedStep> SeedSteps() {
  // One line per step: {"name", SeedFunction}. The shift-schedule issue adds the synthetic
  // demo vehicle and its maps here, the cycles issue the built-in modal cycles.
  static const std::vector<SeedStep> kSteps = {
      {"synthetic-demo", SeedSyntheticDemo},
      {"modal-cycles", SeedModalCycles},
  };
  return kSteps;
}

Status RunSeedSteps(storage::Database& db) {
  HEVCAL_ASSIGN_OR_RETURN(storage::Transaction transaction, storage::Transaction::Begin(db));
  service::Catalog catalog;
  for (const SeedStep& step : SeedSteps()) {
    Status status = step.run(catalog, db, "seed");
    if (!status.ok()) return status.WithContext("seed step " + std::string(step.name));
  }
  return transaction.Commit();
}

int RunSeed(const std::vector<std::string>& argv) {
  auto args = Args::Parse(argv, {"db"});
  if (!args.ok()) return ReportError(args.status(), "hevcal seed");
  auto path = args->Require("db");
  if (!path.ok()) return ReportError(path.status(), "hevcal seed");
  auto db = OpenMigratedDatabase(*path);
  if (!db.ok()) return ReportError(db.status(), *path);
  Status status = RunSeedSteps(**db);
  if (!status.ok()) return ReportError(status, *path);
  std::cout << "seeded " << SeedSteps().size() << " step(s) into " << *path << std::endl;
  return kExitOk;
}

}  // namespace hevcal::cli
