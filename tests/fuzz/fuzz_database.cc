#include "tests/fuzz/fuzz_database.h"

#include <stdlib.h>

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "core/schedule_generator.h"
#include "server/codec/calibration_json.h"
#include "server/codec/model_json.h"
#include "server/storage/calibration_repository.h"
#include "server/storage/migrator.h"
#include "tests/testing/toy_vehicle.h"

namespace hevcal::fuzz {
namespace {

void Require(const Status& status) {
  if (!status.ok()) throw std::runtime_error(status.ToString());
}

}  // namespace

const std::string& FuzzDir() {
  static const std::string dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "hevcal-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    return pattern;
  }();
  return dir;
}

std::string FuzzDatabasePath() {
  FuzzDatabase();
  return FuzzDir() + "/fuzz.db";
}

service::Catalog& FuzzCatalog() {
  static service::Catalog* catalog = new service::Catalog();
  return *catalog;
}

storage::Database& FuzzDatabase() {
  static storage::Database* db = [] {
    auto opened = storage::Database::Open(FuzzDir() + "/fuzz.db");
    Require(opened.status());
    storage::Database* d = opened->release();
    Require(storage::Migrate(*d).status());
    const VehicleSpec toy = testing::ToyVehicleSpec();
    Require(FuzzCatalog().StoreVehicle(*d, "toy", codec::VehicleToJson(toy), "fuzz").status());
    Require(FuzzCatalog().StoreCycleText(*d, "short", "time_s,speed_mps\n0,0\n1,1\n2,2\n3,0\n", "fuzz").status());
    auto vehicle = Vehicle::Create(toy);
    Require(vehicle.status());
    GenerationParams params;
    params.app = {0.0, 0.5, 1.0};
    params.speed_mps = {0.0, 10.0, 20.0};
    auto schedule = GenerateSchedule(*vehicle, params);
    Require(schedule.status());
    Calibration calibration;
    calibration.name = "cal";
    calibration.schedule = *schedule;
    const nlohmann::json source = {{"vehicle", {{"name", "toy"}, {"version", 1}}}};
    storage::NewCalibration stored;
    stored.name = "cal";
    stored.content = codec::CalibrationToJson(calibration, source).dump();
    stored.source = source.dump();
    stored.created_by = "fuzz";
    Require(FuzzCatalog().StoreCalibration(*d, stored).status());
    return d;
  }();
  return *db;
}

}  // namespace hevcal::fuzz
