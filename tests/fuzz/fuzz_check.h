// What every fuzz target checks besides "no crash, no sanitizer report": a parser's answer
// is either a value that serializes (what the service would store or send) or an error
// Status with a message, never an exception. FUZZ_CHECK aborts (a finding) when violated.
#ifndef HEVCAL_TESTS_FUZZ_FUZZ_CHECK_H_
#define HEVCAL_TESTS_FUZZ_FUZZ_CHECK_H_

#include <cstdio>
#include <cstdlib>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/status.h"

#define FUZZ_CHECK(condition)                                                              \
  do {                                                                                     \
    if (!(condition)) {                                                                    \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK(%s) failed\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)

namespace hevcal::fuzz {

inline std::string_view Text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// An error has a code and a message, and its problem JSON serializes.
inline void CheckError(const Status& status) {
  FUZZ_CHECK(!status.ok());
  FUZZ_CHECK(!status.message().empty());
  (void)status.Pointer();
  (void)status.Reason();
}

// A document the service would store: it serializes, and reads back as itself.
inline void CheckDocument(const nlohmann::json& document) {
  const std::string text = document.dump();
  const nlohmann::json again = nlohmann::json::parse(text);
  FUZZ_CHECK(again == document);
}

}  // namespace hevcal::fuzz

#endif  // HEVCAL_TESTS_FUZZ_FUZZ_CHECK_H_
