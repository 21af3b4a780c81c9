// JSON Schemas (draft 2020-12, as OpenAPI 3.1 uses them) of the documents the codecs read
// and write: maps, vehicles, cycles, schedules and calibrations. Each sits beside its
// codec's field names; the API test openapi.validate checks live responses against them,
// so a codec that drifts from its schema fails there.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_SCHEMAS_H_
#define HEVCAL_SERVER_CODEC_SCHEMAS_H_

#include <nlohmann/json.hpp>

namespace hevcal::codec {

nlohmann::json EngineSchema();
nlohmann::json MotorSchema();
nlohmann::json BatterySchema();
// Any of the three (by "kind").
nlohmann::json MapSchema();
// A vehicle with its maps inline (`stored` false) or as pinned references (`stored` true).
nlohmann::json VehicleSchema(bool stored);
nlohmann::json CycleSchema();
nlohmann::json ScheduleSchema();
nlohmann::json CalibrationSchema();

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_SCHEMAS_H_
