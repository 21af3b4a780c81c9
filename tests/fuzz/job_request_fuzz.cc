// Job requests as POST /api/v1/jobs takes them: the strict parse, then the runner of the
// request's "type" reads it (JobRunner::ReadRequest: the typed request, every params codec —
// generation, torque split, DP, optimizer options) and resolves it (Prepare: the references,
// the limits) against a database holding a toy vehicle, a short cycle and a calibration.
// Whatever is accepted must serialize (the canonical request and the inputs are stored
// with the job) and read back.
#include <memory>

#include "server/codec/json_parse.h"
#include "server/jobs/job_runner.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_database.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto runners = hevcal::jobs::DefaultRunners();
  hevcal::storage::Database& db = hevcal::fuzz::FuzzDatabase();
  const auto parsed = hevcal::codec::ParseJson(hevcal::fuzz::Text(data, size));
  if (!parsed.ok() || !parsed->is_object()) return 0;
  const auto type = parsed->find("type");
  if (type == parsed->end() || !type->is_string()) return 0;
  for (const auto& runner : runners) {
    if (runner->type() != type->get<std::string>()) continue;
    const auto request = runner->ReadRequest(*parsed);
    if (!request.ok()) {
      hevcal::fuzz::CheckError(request.status());
      continue;
    }
    const nlohmann::json canonical = runner->RequestJson(**request);
    hevcal::fuzz::CheckDocument(canonical);
    FUZZ_CHECK(runner->ReadRequest(canonical).ok());
    const auto inputs = runner->Prepare(hevcal::fuzz::FuzzCatalog(), db, **request);
    if (!inputs.ok()) {
      hevcal::fuzz::CheckError(inputs.status());
      continue;
    }
    const nlohmann::json stored = runner->InputsJson(**inputs);
    hevcal::fuzz::CheckDocument(stored);
    FUZZ_CHECK(runner->ReadInputs(stored).ok());
  }
  return 0;
}
