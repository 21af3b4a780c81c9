// The immutable domain objects of stored versions, as the service layer (catalog.h) hands
// them out: each decoded once from its stored content and shared read-only by every
// request and job that needs it. Mutable facts about a version (a calibration's draft or
// released state) are not part of them; read those from storage when they matter.
//
// Immutable after construction; safe to share across threads.
#ifndef HEVCAL_SERVER_SERVICE_VERSIONS_H_
#define HEVCAL_SERVER_SERVICE_VERSIONS_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

#include "core/battery.h"
#include "core/drive_cycle.h"
#include "core/engine.h"
#include "core/motor.h"
#include "core/vehicle.h"
#include "server/codec/calibration_json.h"
#include "server/codec/label_profile.h"
#include "server/codec/model_json.h"
#include "server/codec/reference_json.h"
#include "server/storage/versioned_repository.h"
#include "server/testcell/testrun_meta.h"

namespace hevcal::service {

using Json = nlohmann::json;

// The kinds of stored documents, for decode counting.
enum class DocumentKind { kEngine, kMotor, kBattery, kVehicle, kCycle, kCalibration, kLabelProfile, kTestRun };
inline constexpr DocumentKind kDocumentKinds[] = {DocumentKind::kEngine,       DocumentKind::kMotor,
                                                  DocumentKind::kBattery,      DocumentKind::kVehicle,
                                                  DocumentKind::kCycle,        DocumentKind::kCalibration,
                                                  DocumentKind::kLabelProfile, DocumentKind::kTestRun};
// "engine", "motor", "battery", "vehicle", "cycle", "calibration", "label_profile", "testrun".
std::string_view DocumentKindName(DocumentKind kind);
DocumentKind MapDocumentKind(codec::MapKind kind);

struct PinnedMap {
  std::string name;
  std::int64_t version = 0;
};

// An engine, motor or battery map version: its info, stored content and validated spec.
struct MapVersion {
  storage::VersionInfo info;
  std::shared_ptr<const Json> content;
  std::variant<EngineSpec, MotorSpec, BatterySpec> spec;
};

// A vehicle version with the maps it pins, as one model.
struct VehicleVersion {
  storage::VersionInfo info;
  std::shared_ptr<const Json> content;   // as stored: maps as pinned references
  std::shared_ptr<const Vehicle> model;  // built with the pinned maps
  PinnedMap engine, motor, battery;
  // The battery window, fractions (the model's battery()).
  double soc_min() const { return model->battery().soc_min(); }
  double soc_max() const { return model->battery().soc_max(); }
  // {"battery": {"name","version"}, "engine": .., "motor": ..}: what a calibration's
  // source records.
  Json MapsJson() const;
};

struct CycleVersion {
  storage::VersionInfo info;
  std::shared_ptr<const Json> content;
  DriveCycle cycle;
};

// A calibration version's immutable part: its identity, where it came from and the
// decoded document.
struct CalibrationVersion {
  std::string name;
  std::int64_t version = 0;
  std::string sha256;
  std::string created_by;
  std::string created_at;
  std::int64_t job_id = 0;
  std::string note;
  std::shared_ptr<const Json> content;
  codec::CalibrationDocument document;  // document.calibration.name is "name vN"
};

// A measured test-cell run's version (issue 14): what it was bound to at upload, its meta
// and the uploaded file's bytes (decoded again for each evaluation; the stored content
// holds the measured summary).
struct TestRunVersion {
  storage::VersionInfo info;
  std::shared_ptr<const Json> content;
  codec::ResolvedVersion vehicle;
  std::optional<codec::ResolvedVersion> calibration;  // what the car ran, when given
  codec::ResolvedCycle cycle;
  testcell::TestRunMeta meta;
  std::string file_name;
  std::shared_ptr<const std::string> file;
};

// A label profile version (issue 15): how exports name, type and lay out the calibration.
struct ProfileVersion {
  storage::VersionInfo info;
  std::shared_ptr<const Json> content;
  codec::LabelProfile profile;  // validated; profile.name is the stored name
};

}  // namespace hevcal::service

#endif  // HEVCAL_SERVER_SERVICE_VERSIONS_H_
