#include "server/util/etag.h"

namespace hevcal::util {

bool EtagListMatches(std::string_view header, std::string_view etag, EtagComparison comparison) {
  while (!header.empty()) {
    const std::size_t comma = header.find(',');
    std::string_view candidate = header.substr(0, comma);
    while (!candidate.empty() && (candidate.front() == ' ' || candidate.front() == '\t')) candidate.remove_prefix(1);
    while (!candidate.empty() && (candidate.back() == ' ' || candidate.back() == '\t')) candidate.remove_suffix(1);
    const bool weak = candidate.starts_with("W/");
    if (weak) candidate.remove_prefix(2);
    if (candidate == "*") return true;
    if (candidate == etag && (!weak || comparison == EtagComparison::kWeak)) return true;
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  return false;
}

}  // namespace hevcal::util
