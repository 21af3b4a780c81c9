#include "server/codec/csv.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>

namespace hevcal::codec {
namespace {

std::string Trimmed(std::string_view field) {
  const auto keep = [](char c) { return c != ' ' && c != '\t' && c != '\r' && c != '"'; };
  while (!field.empty() && !keep(field.front())) field.remove_prefix(1);
  while (!field.empty() && !keep(field.back())) field.remove_suffix(1);
  return std::string(field);
}

bool Blank(std::string_view line) { return line.find_first_not_of(" \t\r") == std::string_view::npos; }

}  // namespace

std::vector<TextLine> AllLines(std::string_view text) {
  if (text.starts_with("\xef\xbb\xbf")) text.remove_prefix(3);
  std::vector<TextLine> lines;
  int number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({++number, line});
    start = end + 1;
  }
  return lines;
}

std::vector<TextLine> ContentLines(std::string_view text) {
  std::vector<TextLine> lines = AllLines(text);
  std::erase_if(lines, [](const TextLine& line) { return Blank(line.text) || line.text.front() == '#'; });
  return lines;
}

std::vector<std::string> SplitCsvLine(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(Trimmed(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::vector<std::string> SplitTextFields(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (start <= line.size()) {
    const std::size_t end = std::min(line.find_first_of(" \t,", start), line.size());
    std::string field = Trimmed(line.substr(start, end - start));
    if (!field.empty()) fields.push_back(std::move(field));
    start = end + 1;
  }
  return fields;
}

std::optional<double> ParseNumber(std::string_view text) {
  if (text.empty()) return std::nullopt;
  if (text.front() == '+') text.remove_prefix(1);
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc() && end == text.data() + text.size()) return value;
  // from_chars rejects "nan"/"inf" spelled in other cases and out-of-range values; let
  // strtod decide those.
  const std::string copy(text);
  char* stop = nullptr;
  value = std::strtod(copy.c_str(), &stop);
  if (copy.empty() || stop != copy.c_str() + copy.size()) return std::nullopt;
  return value;
}

std::string AsciiLower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

}  // namespace hevcal::codec
