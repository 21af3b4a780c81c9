#include "server/service/catalog.h"

#include <gtest/gtest.h>

#include "server/codec/model_json.h"
#include "server/storage/database.h"
#include "server/storage/migrator.h"
#include "server/storage/repositories.h"
#include "server/util/clock.h"
#include "tests/server/temp_dir.h"
#include "tests/testing/shared_data.h"

namespace hevcal::service {
namespace {

using codec::Json;

class CatalogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    storage::DatabaseOptions options;
    options.clock = &clock_;
    auto db = storage::Database::Open(dir_.File("catalog.db"), options);
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    db_ = std::move(db).value();
    ASSERT_TRUE(storage::Migrate(*db_).ok());
  }

  void StoreDemo() {
    const auto vehicle = catalog_.StoreVehicle(*db_, "", Json::parse(testing::ReadShared("data/json/vehicles/p3-camaro-demo.json")),
                                               "test");
    ASSERT_TRUE(vehicle.ok()) << vehicle.status().ToString();
    for (const char* cycle : {"udds", "hwfet", "us06"}) {
      const auto stored = catalog_.StoreCycleText(*db_, cycle, testing::ReadShared(std::string("data/cycles/") + cycle + ".csv"),
                                                  "test");
      ASSERT_TRUE(stored.ok()) << stored.status().ToString();
    }
  }

  testing::TempDir dir_;
  util::FakeClock clock_;
  std::unique_ptr<storage::Database> db_;
  Catalog catalog_;
};

TEST_F(CatalogTest, StoresWithTheClocksTimeAndTheSameContentTwiceIsOneVersion) {
  const Json engine = Json::parse(testing::ReadShared("data/json/maps/engine-saturn-1p9l.json"));
  auto first = catalog_.StoreMap(*db_, "engine", "", engine, "test");
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_TRUE(first->created);
  EXPECT_EQ(first->info.created_at, "2026-01-01T00:00:00.000Z");
  clock_.Advance(std::chrono::milliseconds(1500));
  auto again = catalog_.StoreMap(*db_, "engine", "", engine, "test");
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->created);
  EXPECT_EQ(again->info.version, 1);
  // Every field error of the body at once, nothing stored.
  Json broken = engine;
  broken["name"] = "broken";
  broken.erase("min_rpm");
  broken["fuel_gsp"] = 1;
  const Status bad = catalog_.StoreMap(*db_, "engine", "", broken, "test").status();
  ASSERT_GE(bad.issues().size(), 2u);
  EXPECT_EQ(bad.issues()[0].pointer, "/min_rpm");
  EXPECT_EQ(bad.issues()[1].pointer, "/fuel_gsp");
  EXPECT_EQ(storage::MapRepository().Latest(*db_, "engine", "broken").status().code(), StatusCode::kNotFound);
}

TEST_F(CatalogTest, DecodesEachStoredVersionOnce) {
  StoreDemo();
  // Storing validated the vehicle through the maps it pins (decoded, not yet cached: the
  // upload's transaction was still open).
  const std::uint64_t engines = catalog_.decodes(DocumentKind::kEngine);
  auto a = catalog_.Vehicle(*db_, "p3-camaro-demo", 1);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  auto b = catalog_.Vehicle(*db_, "p3-camaro-demo", 1);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->get(), b->get());  // the same immutable object
  EXPECT_EQ(catalog_.decodes(DocumentKind::kVehicle), 1u);
  EXPECT_EQ(catalog_.decodes(DocumentKind::kEngine), engines + 1);
  EXPECT_EQ((*a)->engine.version, 1);
  EXPECT_DOUBLE_EQ((*a)->soc_min(), (*a)->model->battery().soc_min());
  // The resolved JSON and the window check read the decoded version.
  ASSERT_TRUE(catalog_.ResolvedVehicleJson(*db_, "p3-camaro-demo", 1).ok());
  codec::ResolvedVersion vehicle{"p3-camaro-demo", 1, ""};
  EXPECT_TRUE(catalog_.CheckSocInWindow(*db_, vehicle, 35, "/initial_soc_pct").ok());
  EXPECT_EQ(catalog_.CheckSocInWindow(*db_, vehicle, 5, "/initial_soc_pct").Pointer(), "/initial_soc_pct");
  EXPECT_EQ(catalog_.decodes(DocumentKind::kVehicle), 1u);
  EXPECT_EQ(catalog_.decodes(DocumentKind::kEngine), engines + 1);
  EXPECT_EQ(catalog_.Vehicle(*db_, "p3-camaro-demo", 2).status().code(), StatusCode::kNotFound);
}

TEST_F(CatalogTest, ResolvesReferencesAndLaysOutCompositesOnce) {
  StoreDemo();
  codec::VersionReference eec2;
  eec2.name = "eec2";
  auto resolved = catalog_.ResolveCycle(*db_, eec2, "/cycle");
  ASSERT_TRUE(resolved.ok()) << resolved.status().ToString();
  EXPECT_TRUE(resolved->composite);
  EXPECT_EQ(resolved->cycles.size(), 3u);
  auto ready = catalog_.Ready(*db_, *resolved);
  ASSERT_TRUE(ready.ok()) << ready.status().ToString();
  EXPECT_EQ((*ready)->name, "eec2");
  EXPECT_EQ((*ready)->segment_names.size(), 4u);
  EXPECT_NEAR((*ready)->cycle.duration_s(), 3740, 1);
  auto again = catalog_.Ready(*db_, *resolved);
  EXPECT_EQ(ready->get(), again->get());
  EXPECT_EQ(catalog_.decodes(DocumentKind::kCycle), 3u);
  // Missing references are field errors at the reference.
  codec::VersionReference nope;
  nope.name = "nope";
  EXPECT_EQ(catalog_.ResolveVehicle(*db_, nope, "/vehicle").status().Pointer(), "/vehicle");
  EXPECT_EQ(catalog_.ResolveCycle(*db_, nope, "/cycles/1").status().Pointer(), "/cycles/1");
  EXPECT_EQ(catalog_.ResolveCalibration(*db_, nope, "/calibration").status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace hevcal::service
