// multipart/form-data map uploads: the body split into parts (http::ParseMultipart), then
// the grid CSVs and form fields made into a map (codec::MapJsonFromForm) and validated like a
// JSON upload; and each file part read as a cycle upload reads its one file part
// (codec::CycleFromText: JSON, CSV or EPA text by content). The first line of the input is the Content-Type header; the rest the body.
#include "server/codec/map_form.h"
#include "server/codec/model_json.h"
#include "server/http/multipart.h"
#include "server/service/catalog.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = hevcal::fuzz::Text(data, size);
  const std::size_t eol = text.find('\n');
  const std::string_view content_type =
      eol == std::string_view::npos ? "multipart/form-data; boundary=b" : text.substr(0, eol);
  const std::string_view body = eol == std::string_view::npos ? text : text.substr(eol + 1);
  const auto parts = hevcal::http::ParseMultipart(content_type, body);
  if (!parts.ok()) {
    hevcal::fuzz::CheckError(parts.status());
    return 0;
  }
  for (const auto& part : *parts) {
    FUZZ_CHECK(!part.name.empty());
    if (!part.is_file()) continue;
    const auto cycle = hevcal::codec::CycleFromText(part.body, "fuzz");
    if (cycle.ok()) {
      hevcal::fuzz::CheckDocument(hevcal::codec::CycleToJson(*cycle));
    } else {
      hevcal::fuzz::CheckError(cycle.status());
    }
  }
  for (const char* kind : {"engine", "motor", "battery"}) {
    const auto map = hevcal::codec::MapJsonFromForm(kind, "fuzz", *parts);
    if (!map.ok()) {
      hevcal::fuzz::CheckError(map.status());
      continue;
    }
    hevcal::fuzz::CheckDocument(*map);
    const auto canonical = hevcal::service::CanonicalMap(kind, "fuzz", *map);
    if (canonical.ok()) {
      hevcal::fuzz::CheckDocument(*canonical);
    } else {
      hevcal::fuzz::CheckError(canonical.status());
    }
  }
  return 0;
}
