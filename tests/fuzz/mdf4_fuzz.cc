// ASAM MDF4 measurement files as test-run uploads bring them: the block reader
// (mdf4::ParseMdf4, with a small decode budget so that a DZ bomb is an error, not an OOM),
// the channel lookup, then the measured-run decoder (testcell::DecodeMeasuredFile) with
// the channels guessed by name, as an upload without a channel mapping is read.
#include <cmath>

#include "server/mdf4/mdf4_reader.h"
#include "server/testcell/measured_file.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/measured_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = hevcal::fuzz::Text(data, size);
  hevcal::mdf4::ReadOptions options;
  options.max_decoded_bytes = std::uint64_t{16} << 20;
  const auto file = hevcal::mdf4::ParseMdf4(bytes, options);
  if (!file.ok()) {
    hevcal::fuzz::CheckError(file.status());
  } else {
    for (const auto& group : file->groups) {
      for (const auto& channel : group.channels) {
        FUZZ_CHECK(channel.values.size() == group.time_s.size());
        FUZZ_CHECK(channel.invalid.empty() || channel.invalid.size() == channel.values.size());
      }
    }
    for (const auto& unsupported : file->unsupported) FUZZ_CHECK(!unsupported.Message().empty());
    for (const char* name : {"time", "speed", "soc", "nmot", "missing"}) {
      const auto found = file->Find(name);
      if (!found.ok()) hevcal::fuzz::CheckError(found.status());
    }
  }
  hevcal::testcell::TestRunMeta meta;
  meta.format = "mf4";
  const auto decoded = hevcal::testcell::DecodeMeasuredFile(bytes, meta);
  if (decoded.ok()) {
    hevcal::fuzz::CheckMeasuredRun(decoded->run);
  } else {
    hevcal::fuzz::CheckError(decoded.status());
  }
  return 0;
}
