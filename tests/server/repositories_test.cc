#include <gtest/gtest.h>

#include "server/storage/calibration_repository.h"
#include "server/storage/job_repository.h"
#include "server/storage/migrator.h"
#include "server/storage/repositories.h"
#include "server/storage/token_repository.h"
#include "server/storage/validation_repository.h"
#include "server/util/sha256.h"
#include "tests/server/temp_dir.h"

namespace hevcal::storage {
namespace {

using hevcal::testing::TempDir;

class RepositoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto db = Database::Open(dir_.File("r.db"));
    ASSERT_TRUE(db.ok());
    db_ = std::move(db).value();
    ASSERT_TRUE(Migrate(*db_).ok());
  }
  Result<PutOutcome> Put(const VersionedRepository& repository, std::string_view kind, std::string_view name,
                         std::string_view content) {
    auto transaction = Transaction::Begin(*db_);
    if (!transaction.ok()) return transaction.status();
    auto outcome = repository.Put(*db_, kind, name, content, "tester");
    if (outcome.ok()) {
      Status committed = transaction->Commit();
      if (!committed.ok()) return committed;
    }
    return outcome;
  }

  TempDir dir_;
  std::unique_ptr<Database> db_;
};

TEST_F(RepositoryTest, VersionsAreNumberedAndContentAddressed) {
  const auto& maps = MapRepository();
  auto v1 = Put(maps, "engine", "e1", R"({"a":1})");
  ASSERT_TRUE(v1.ok()) << v1.status().ToString();
  EXPECT_TRUE(v1->created);
  EXPECT_EQ(v1->info.version, 1);
  EXPECT_EQ(v1->info.sha256, util::Sha256Hex(R"({"a":1})"));
  EXPECT_EQ(v1->info.created_by, "tester");
  auto same = Put(maps, "engine", "e1", R"({"a":1})");
  ASSERT_TRUE(same.ok());
  EXPECT_FALSE(same->created);
  EXPECT_EQ(same->info.version, 1);
  auto v2 = Put(maps, "engine", "e1", R"({"a":2})");
  ASSERT_TRUE(v2.ok());
  EXPECT_TRUE(v2->created);
  EXPECT_EQ(v2->info.version, 2);
  // Same name, other kind: its own numbering.
  auto motor = Put(maps, "motor", "e1", R"({"a":2})");
  ASSERT_TRUE(motor.ok());
  EXPECT_EQ(motor->info.version, 1);

  EXPECT_EQ(maps.Get(*db_, "engine", "e1", 1)->content, R"({"a":1})");
  EXPECT_EQ(maps.Latest(*db_, "engine", "e1")->info.version, 2);
  EXPECT_EQ(maps.Versions(*db_, "engine", "e1")->size(), 2u);
  EXPECT_EQ(maps.Get(*db_, "engine", "e1", 3).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(maps.Latest(*db_, "engine", "nope").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(maps.Versions(*db_, "battery", "e1").status().code(), StatusCode::kNotFound);

  auto list = maps.List(*db_, "engine");
  ASSERT_TRUE(list.ok());
  ASSERT_EQ(list->size(), 1u);
  EXPECT_EQ((*list)[0].name, "e1");
  EXPECT_EQ((*list)[0].latest_version, 2);
  EXPECT_EQ((*list)[0].version_count, 2);
  EXPECT_EQ((*list)[0].latest_sha256, v2->info.sha256);
}

TEST_F(RepositoryTest, TablesWithoutKind) {
  ASSERT_TRUE(Put(CycleRepository(), "", "b", "{}").ok());
  ASSERT_TRUE(Put(CycleRepository(), "", "a", "[]").ok());
  auto list = CycleRepository().List(*db_, "");
  ASSERT_TRUE(list.ok());
  ASSERT_EQ(list->size(), 2u);
  EXPECT_EQ((*list)[0].name, "a");
  EXPECT_EQ(CycleRepository().Get(*db_, "", "b", 1)->content, "{}");
}

TEST_F(RepositoryTest, PutNeedsATransactionAndAValidName) {
  EXPECT_EQ(MapRepository().Put(*db_, "engine", "e", "{}", "t").status().code(), StatusCode::kInternal);
  for (const char* name : {"", "a b", "../x", "-leading", "x/y", "é"}) {
    EXPECT_EQ(Put(MapRepository(), "engine", name, "{}").status().code(), StatusCode::kInvalidArgument) << name;
  }
  EXPECT_TRUE(Put(MapRepository(), "engine", "Ok_name-1.2", "{}").ok());
  EXPECT_EQ(Put(MapRepository(), "turbine", "t", "{}").status().code(), StatusCode::kInvalidArgument);
}

TEST_F(RepositoryTest, VehicleMapReferencesMustExist) {
  ASSERT_TRUE(Put(MapRepository(), "engine", "e", "{}").ok());
  ASSERT_TRUE(Put(VehicleRepository(), "", "v", "{}").ok());
  auto transaction = Transaction::Begin(*db_);
  ASSERT_TRUE(transaction.ok());
  EXPECT_TRUE(RecordVehicleMaps(*db_, "v", 1, {{"engine", "e", 1}}).ok());
  const Status missing = RecordVehicleMaps(*db_, "v", 1, {{"motor", "m", 1}});
  EXPECT_EQ(missing.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(missing.Pointer(), "/motor");
  ASSERT_TRUE(transaction->Commit().ok());
  auto refs = VehicleMaps(*db_, "v", 1);
  ASSERT_TRUE(refs.ok());
  ASSERT_EQ(refs->size(), 1u);
  EXPECT_EQ((*refs)[0].name, "e");
}

TEST_F(RepositoryTest, ReleaseRecordsBelongToReleasedVersionsAndNeverChange) {
  NewCalibration c;
  c.name = "cal";
  c.content = R"({"kind":"calibration"})";
  c.source = "{}";
  c.created_by = "tester";
  ASSERT_TRUE(PutCalibration(*db_, c).ok());
  ASSERT_TRUE(Put(LabelProfileRepository(), "", "tcu", R"({"kind":"label_profile"})").ok());
  ReleaseRecord record{"cal", 1, "tcu", 1, "kid", R"({"m":1})", "c2ln", 0, ""};
  EXPECT_EQ(PutReleaseRecord(*db_, record).code(), StatusCode::kFailedPrecondition);  // a draft
  EXPECT_EQ(GetReleaseRecord(*db_, "cal", 1).status().code(), StatusCode::kNotFound);
  ASSERT_TRUE(ReleaseCalibration(*db_, "cal", 1, "releaser", "why").ok());
  ReleaseRecord missing_profile = record;
  missing_profile.profile_version = 2;
  EXPECT_EQ(PutReleaseRecord(*db_, missing_profile).code(), StatusCode::kFailedPrecondition);
  ASSERT_TRUE(PutReleaseRecord(*db_, record).ok());
  EXPECT_EQ(PutReleaseRecord(*db_, record).code(), StatusCode::kAlreadyExists);
  const auto read = GetReleaseRecord(*db_, "cal", 1);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(read->profile_name, "tcu");
  EXPECT_EQ(read->profile_version, 1);
  EXPECT_EQ(read->manifest, record.manifest);
  EXPECT_EQ(read->signature, record.signature);
  // The database refuses any change.
  EXPECT_FALSE(db_->Exec("UPDATE calibration_releases SET signature = 'x'").ok());
  EXPECT_FALSE(db_->Exec("DELETE FROM calibration_releases").ok());
  // The built-in profile is stored as NULLs and read back as an empty name.
  c.content = R"({"kind":"calibration","v":2})";
  ASSERT_TRUE(PutCalibration(*db_, c).ok());
  ASSERT_TRUE(ReleaseCalibration(*db_, "cal", 2, "releaser", "why").ok());
  ASSERT_TRUE(PutReleaseRecord(*db_, ReleaseRecord{"cal", 2, "", 0, "kid", "{}", "c2ln", 0, "dyno verified"}).ok());
  EXPECT_EQ(GetReleaseRecord(*db_, "cal", 2)->profile_name, "");
  EXPECT_EQ(GetReleaseRecord(*db_, "cal", 2)->override_reason, "dyno verified");
  EXPECT_EQ(GetReleaseRecord(*db_, "cal", 2)->validation_job_id, 0);
  EXPECT_EQ(GetReleaseRecord(*db_, "cal", 1)->override_reason, "");
}

TEST_F(RepositoryTest, ValidationsAreKeptOncePerJobAndTheNewestIsTheLatest) {
  NewCalibration c;
  c.name = "cal";
  c.content = R"({"kind":"calibration"})";
  c.source = "{}";
  c.created_by = "tester";
  ASSERT_TRUE(PutCalibration(*db_, c).ok());
  EXPECT_EQ(LatestValidation(*db_, "cal", 1).status().code(), StatusCode::kNotFound);
  ValidationRecord v;
  v.name = "cal";
  v.version = 1;
  v.vehicle_name = "car";
  v.vehicle_version = 1;
  v.report = R"({"cases":[]})";
  v.params = "{}";
  v.created_by = "tester";
  for (const bool passed : {false, true}) {
    auto job = InsertJob(*db_, "validate", "{}", "{}", "tester");
    ASSERT_TRUE(job.ok());
    v.job_id = *job;
    v.passed = passed;
    auto stored = PutValidation(*db_, v);
    ASSERT_TRUE(stored.ok()) << stored.status().ToString();
    EXPECT_FALSE(stored->created_at.empty());
  }
  auto latest = LatestValidation(*db_, "cal", 1);
  ASSERT_TRUE(latest.ok());
  EXPECT_EQ(latest->job_id, v.job_id);
  EXPECT_TRUE(latest->passed);
  EXPECT_EQ(latest->vehicle_mismatch, "");
  // A job run again after a crash keeps what its first attempt stored.
  ValidationRecord again = v;
  again.passed = false;
  again.vehicle_mismatch = "other car";
  auto kept = PutValidation(*db_, again);
  ASSERT_TRUE(kept.ok());
  EXPECT_TRUE(kept->passed);
  EXPECT_EQ(*db_->QueryInt("SELECT COUNT(*) FROM calibration_validations"), 2);
  // A validation of a version that does not exist is refused; none ever changes.
  ValidationRecord orphan = v;
  orphan.job_id = *InsertJob(*db_, "validate", "{}", "{}", "tester");
  orphan.version = 9;
  EXPECT_FALSE(PutValidation(*db_, orphan).ok());
  EXPECT_FALSE(db_->Exec("UPDATE calibration_validations SET passed = 1").ok());
  EXPECT_FALSE(db_->Exec("DELETE FROM calibration_validations").ok());
}

TEST_F(RepositoryTest, TokensAreStoredAsHashesOnly) {
  auto created = CreateToken(*db_, "engineer", "bot", "admin");
  ASSERT_TRUE(created.ok());
  EXPECT_EQ(created->token.rfind("hev_", 0), 0u);
  EXPECT_EQ(created->token.size(), 4u + 64u);
  EXPECT_EQ(*db_->QueryInt("SELECT COUNT(*) FROM tokens WHERE token_sha256 = '" + util::Sha256Hex(created->token) + "'"),
            1);
  auto found = FindTokenBySha256(*db_, util::Sha256Hex(created->token));
  ASSERT_TRUE(found.ok());
  EXPECT_EQ(found->name, "bot");
  EXPECT_EQ(found->role, "engineer");
  EXPECT_EQ(CreateToken(*db_, "engineer", "bot", "admin").status().code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(CreateToken(*db_, "emperor", "", "admin").status().code(), StatusCode::kInvalidArgument);
  auto unnamed = CreateToken(*db_, "viewer", "", "admin");
  ASSERT_TRUE(unnamed.ok());
  EXPECT_EQ(unnamed->record.name.rfind("viewer-", 0), 0u);
  EXPECT_NE(unnamed->token, created->token);
  ASSERT_TRUE(RevokeToken(*db_, created->record.id).ok());
  EXPECT_EQ(FindTokenBySha256(*db_, util::Sha256Hex(created->token)).status().code(), StatusCode::kUnauthenticated);
  EXPECT_EQ(RevokeToken(*db_, created->record.id).code(), StatusCode::kNotFound);
  EXPECT_EQ(ListTokens(*db_)->size(), 2u);
}

}  // namespace
}  // namespace hevcal::storage
