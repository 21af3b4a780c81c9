#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/schedule_generator.h"
#include "server/cli/command.h"
#include "server/cli/seed.h"
#include "server/codec/model_json.h"
#include "server/service/catalog.h"

namespace hevcal::cli {
namespace {

TEST(SeedSyntheticDemo, StoresTheDemoVehicleOnceAndItGeneratesASchedule) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hevcal-seed-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    auto db = OpenMigratedDatabase((dir / "seed.db").string());
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    ASSERT_TRUE(RunSeedSteps(**db).ok());
    ASSERT_TRUE(RunSeedSteps(**db).ok());  // idempotent: still version 1
    service::Catalog catalog;
    auto vehicle = catalog.ResolvedVehicleJson(**db, "p3-synthetic-demo", 1);
    ASSERT_TRUE(vehicle.ok()) << vehicle.status().ToString();
    EXPECT_EQ(catalog.ResolvedVehicleJson(**db, "p3-synthetic-demo", 2).status().code(), StatusCode::kNotFound);
    auto model = codec::VehicleModelFromJson(*vehicle);
    ASSERT_TRUE(model.ok()) << model.status().ToString();
    EXPECT_EQ(model->engine().spec().name, "synthetic-si-2p4l");
    auto schedule = GenerateSchedule(*model, GenerationParams{});
    EXPECT_TRUE(schedule.ok());
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hevcal::cli
