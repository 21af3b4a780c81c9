#include "server/codec/delimited_text.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>

namespace hevcal::codec {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Record {
  int line = 0;
  std::vector<std::string> cells;
};

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view TrimView(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool BlankRecord(const Record& r) {
  return std::all_of(r.cells.begin(), r.cells.end(), [](const std::string& c) { return c.empty(); });
}

// Which separator: the one on the most of the first 20 content lines (ties: tab, ';', ',').
char DetectSeparator(std::string_view text) {
  std::array<int, 3> lines{};  // tab, ';', ','
  int seen = 0;
  size_t start = 0;
  while (start < text.size() && seen < 20) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = TrimView(text.substr(start, end - start));
    start = end + 1;
    if (line.empty() || line.front() == '#') continue;
    ++seen;
    bool quoted = false;
    std::array<bool, 3> has{};
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (quoted) continue;
      if (c == '\t') has[0] = true;
      if (c == ';') has[1] = true;
      if (c == ',') has[2] = true;
    }
    for (int k = 0; k < 3; ++k) lines[k] += has[k] ? 1 : 0;
  }
  int best = 2;  // ',' when nothing separates (a one-column file)
  for (int k : {0, 1, 2}) {
    if (lines[k] > lines[best] || (lines[k] == lines[best] && lines[k] > 0 && k < best)) best = k;
  }
  return "\t;,"[best];
}

// Splits the text into records; comment lines go to `comments`.
Status Tokenize(std::string_view text, char sep, std::vector<Record>* records, std::vector<std::string>* comments) {
  int line = 1;
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    // Start of a line: comment?
    size_t j = i;
    while (j < n && (text[j] == ' ' || text[j] == '\t')) ++j;
    if (j < n && text[j] == '#') {
      size_t end = text.find('\n', j);
      if (end == std::string_view::npos) end = n;
      comments->push_back(std::string(TrimView(text.substr(j + 1, end - j - 1))));
      i = end + 1;
      ++line;
      continue;
    }
    Record r;
    r.line = line;
    std::string cell;
    bool quoted_cell = false;
    bool in_quotes = false;
    bool done = false;
    while (!done) {
      if (i >= n) {
        if (in_quotes) return Status::InvalidArgument("line " + std::to_string(r.line) + ": a quote is never closed");
        done = true;
        break;
      }
      const char c = text[i++];
      if (in_quotes) {
        if (c == '"') {
          if (i < n && text[i] == '"') {
            cell += '"';
            ++i;
          } else {
            in_quotes = false;
          }
        } else {
          if (c == '\n') ++line;
          cell += c;
        }
        continue;
      }
      if (c == '"' && TrimView(cell).empty() && !quoted_cell) {
        cell.clear();
        in_quotes = true;
        quoted_cell = true;
      } else if (c == sep) {
        r.cells.push_back(std::string(TrimView(cell)));
        cell.clear();
        quoted_cell = false;
      } else if (c == '\n') {
        done = true;
      } else {
        cell += c;
      }
    }
    r.cells.push_back(std::string(TrimView(cell)));
    ++line;
    if (!BlankRecord(r)) records->push_back(std::move(r));
  }
  return Status::Ok();
}

// A line of data: most of its non-empty cells are numbers (a text column such as a phase
// or a mode may sit among them).
bool IsNumberRecord(const Record& r, bool decimal_comma) {
  int numbers = 0;
  int filled = 0;
  for (const std::string& c : r.cells) {
    if (c.empty()) continue;
    ++filled;
    if (ParseNumberCell(c, decimal_comma)) ++numbers;
  }
  return numbers > 0 && 2 * numbers > filled;
}

std::string StripBrackets(std::string_view s) {
  s = TrimView(s);
  if (s.size() >= 2 && ((s.front() == '[' && s.back() == ']') || (s.front() == '(' && s.back() == ')'))) {
    return std::string(TrimView(s.substr(1, s.size() - 2)));
  }
  return std::string(s);
}

bool KnownUnit(std::string_view unit) {
  static const char* const kUnits[] = {
      "s", "sec", "ms", "min", "h", "km/h", "kph", "kmh", "km/hr", "m/s", "mps", "mph", "mi/h", "rpm", "1/min",
      "min-1", "u/min", "rev/min", "rad/s", "nm", "n·m", "n*m", "n.m", "n m", "g/s", "g/h", "kg/h", "kg/s", "mg/s",
      "l/h", "ml/s", "l/s", "a", "ma", "ka", "v", "mv", "kv", "%", "-", "1", "°c", "degc", "deg c", "c", "k", "kpa",
      "pa", "bar", "mbar", "hpa", "m", "km", "mi", "m/s²", "m/s^2", "m/s2", "w", "kw", "kwh", "wh", "deg", "°",
      "rad", "ah", "hz", "g", "kg", "l", "ppm", "g/km", "g/mi", "kph/s", "mph/s", "n", "kn", "j", "kj", "mj"};
  const std::string u = Lower(TrimView(unit));
  for (const char* k : kUnits) {
    if (u == k) return true;
  }
  return false;
}

bool IsUnitsRecord(const Record& r) {
  bool any = false;
  for (const std::string& c : r.cells) {
    if (c.empty()) continue;
    const std::string_view t = TrimView(c);
    const bool bracketed = t.size() >= 2 && ((t.front() == '[' && t.back() == ']') || (t.front() == '(' && t.back() == ')'));
    if (!bracketed && !KnownUnit(t)) return false;
    any = true;
  }
  return any;
}

}  // namespace

std::optional<double> ParseNumberCell(std::string_view cell, bool allow_decimal_comma, bool* used_comma) {
  std::string_view s = TrimView(cell);
  if (s.empty()) return kNaN;
  if (s == "nan" || s == "NaN" || s == "NAN") return kNaN;
  std::string buffer;
  if (s.find(',') != std::string_view::npos) {
    if (!allow_decimal_comma || s.find('.') != std::string_view::npos ||
        std::count(s.begin(), s.end(), ',') != 1) {
      return std::nullopt;
    }
    buffer = std::string(s);
    std::replace(buffer.begin(), buffer.end(), ',', '.');
    s = buffer;
    if (used_comma != nullptr) *used_comma = true;
  }
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  if (b == e) return std::nullopt;
  double v = 0;
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range) return std::nullopt;
  if (ec != std::errc() || p != e) return std::nullopt;
  return v;
}

NameAndUnit SplitHeaderUnit(std::string_view header) {
  const std::string_view h = TrimView(header);
  if (h.size() >= 2 && (h.back() == ']' || h.back() == ')')) {
    const char open = h.back() == ']' ? '[' : '(';
    const size_t at = h.rfind(open);
    if (at != std::string_view::npos && at > 0) {
      return {std::string(TrimView(h.substr(0, at))), std::string(TrimView(h.substr(at + 1, h.size() - at - 2)))};
    }
  }
  const size_t slash = h.find(" / ");
  if (slash != std::string_view::npos && slash > 0) {
    return {std::string(TrimView(h.substr(0, slash))), std::string(TrimView(h.substr(slash + 3)))};
  }
  const size_t comma = h.rfind(", ");
  if (comma != std::string_view::npos && comma > 0 && KnownUnit(h.substr(comma + 2))) {
    return {std::string(TrimView(h.substr(0, comma))), std::string(TrimView(h.substr(comma + 2)))};
  }
  return {std::string(h), ""};
}

int DelimitedTable::Find(std::string_view name) const {
  const std::string wanted = Lower(TrimView(name));
  for (size_t c = 0; c < columns.size(); ++c) {
    if (Lower(columns[c].name) == wanted || Lower(columns[c].header) == wanted) return static_cast<int>(c);
  }
  return -1;
}

std::string DelimitedTable::ColumnLabel(size_t column) const {
  if (column < columns.size() && !columns[column].header.empty()) return columns[column].header;
  return "column " + std::to_string(column + 1);
}

Result<const std::vector<double>*> DelimitedTable::Numbers(size_t column) const {
  if (column >= columns.size()) return Status::Internal("no column " + std::to_string(column));
  const DelimitedColumn& c = columns[column];
  if (c.bad_line > 0) {
    return Status::InvalidArgument("line " + std::to_string(c.bad_line) + ", " + ColumnLabel(column) +
                                   ": not a number ('" + c.bad_text + "')");
  }
  return &c.values;
}

Result<DelimitedTable> ParseDelimitedText(std::string_view bytes, const DelimitedOptions& options) {
  if (bytes.size() >= 2 && ((bytes[0] == '\xff' && bytes[1] == '\xfe') || (bytes[0] == '\xfe' && bytes[1] == '\xff'))) {
    return Status::InvalidArgument("line 1: UTF-16 text is not supported (save the file as UTF-8)");
  }
  if (bytes.substr(0, 3) == "\xef\xbb\xbf") bytes.remove_prefix(3);
  DelimitedTable t;
  t.separator = DetectSeparator(bytes);
  const bool decimal_comma = t.separator != ',';
  std::vector<Record> records;
  HEVCAL_RETURN_IF_ERROR(Tokenize(bytes, t.separator, &records, &t.comments));
  if (records.empty()) return Status::InvalidArgument("line 1: no header line and no data (the file is empty)");

  size_t first_data = records.size();
  for (size_t i = 0; i < records.size(); ++i) {
    if (IsNumberRecord(records[i], decimal_comma)) {
      first_data = i;
      break;
    }
  }
  if (first_data == 0) {
    return Status::InvalidArgument("line " + std::to_string(records[0].line) +
                                   ": the first line holds numbers; a header line naming the columns must come first");
  }
  if (first_data == records.size()) {
    return Status::InvalidArgument("line " + std::to_string(records.back().line) + ": no line of numbers follows the header");
  }
  size_t header = first_data - 1;
  const Record* units = nullptr;
  if (header >= 1 && IsUnitsRecord(records[header])) {
    units = &records[header];
    --header;
  }
  const Record& head = records[header];
  if (head.cells.size() > options.max_columns) {
    return Status::InvalidArgument("line " + std::to_string(head.line) + ": " + std::to_string(head.cells.size()) +
                                   " columns (at most " + std::to_string(options.max_columns) + ")");
  }
  const size_t rows = records.size() - first_data;
  if (rows > 0 && head.cells.size() > options.max_cells_per_byte * (bytes.size() + 64) / rows) {
    return Status::InvalidArgument("line " + std::to_string(head.line) + ": " + std::to_string(head.cells.size()) +
                                   " columns by " + std::to_string(rows) +
                                   " rows is far more cells than the text holds (most rows are short)");
  }
  t.header_line = head.line;
  t.units_line = units != nullptr ? units->line : 0;
  t.columns.resize(head.cells.size());
  for (size_t c = 0; c < head.cells.size(); ++c) {
    DelimitedColumn& col = t.columns[c];
    col.header = head.cells[c];
    NameAndUnit nu = SplitHeaderUnit(col.header);
    col.name = std::move(nu.name);
    col.unit = std::move(nu.unit);
    if (col.unit.empty() && units != nullptr && c < units->cells.size()) col.unit = StripBrackets(units->cells[c]);
    col.values.reserve(rows);
  }
  t.row_lines.reserve(rows);
  for (size_t i = first_data; i < records.size(); ++i) {
    const Record& r = records[i];
    if (r.cells.size() > t.columns.size()) {
      for (size_t c = t.columns.size(); c < r.cells.size(); ++c) {
        if (!r.cells[c].empty()) {
          return Status::InvalidArgument("line " + std::to_string(r.line) + ": " + std::to_string(r.cells.size()) +
                                         " cells, the header (line " + std::to_string(head.line) + ") has " +
                                         std::to_string(t.columns.size()));
        }
      }
    }
    t.row_lines.push_back(r.line);
    for (size_t c = 0; c < t.columns.size(); ++c) {
      DelimitedColumn& col = t.columns[c];
      if (c >= r.cells.size()) {
        col.values.push_back(kNaN);
        continue;
      }
      bool comma = false;
      const auto v = ParseNumberCell(r.cells[c], decimal_comma, &comma);
      if (v) {
        col.values.push_back(*v);
        t.decimal_comma = t.decimal_comma || comma;
      } else {
        col.values.push_back(kNaN);
        if (col.bad_line == 0) {
          col.bad_line = r.line;
          col.bad_text = r.cells[c].substr(0, 40);
        }
      }
    }
  }
  return t;
}

}  // namespace hevcal::codec
