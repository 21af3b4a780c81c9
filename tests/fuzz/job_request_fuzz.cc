// Job requests as POST /api/v1/jobs takes them: the strict parse, then the runner of the
// request's "type" validates and resolves it (JobRunner::Prepare: every params codec —
// generation, torque split, DP, optimizer options — the references, the limits) against a
// database holding a toy vehicle, a short cycle and a calibration. Whatever Prepare accepts
// must serialize (it is stored as the job's inputs).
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
    const auto inputs = runner->Prepare(db, *parsed);
    if (!inputs.ok()) {
      hevcal::fuzz::CheckError(inputs.status());
    } else {
      hevcal::fuzz::CheckDocument(*inputs);
      (void)parsed->dump();  // the request is stored as given
    }
  }
  return 0;
}
