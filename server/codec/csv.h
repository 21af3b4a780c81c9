// Splitting delimited text: the one place hevcal cuts text into lines and fields, for
// drive-cycle CSVs and EPA text (model_json.h), map grid CSVs (map_form.h) and the
// importer's properties.csv.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_CSV_H_
#define HEVCAL_SERVER_CODEC_CSV_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hevcal::codec {

// One line of a text, numbered from 1 in the original text.
struct TextLine {
  int number = 0;
  std::string_view text;  // without its line break ("\n" or "\r\n")
};

// Every line (a UTF-8 byte order mark at the start is dropped).
std::vector<TextLine> AllLines(std::string_view text);
// The lines that carry content: blank lines and lines starting with '#' are left out.
std::vector<TextLine> ContentLines(std::string_view text);

// "a, b,\"c\"" -> {"a", "b", "c"}: fields between commas, with spaces, tabs and double
// quotes trimmed at both ends (no quoted commas: the data hevcal reads has none). An
// empty line is one empty field.
std::vector<std::string> SplitCsvLine(std::string_view line);
// Fields separated by runs of spaces or tabs, or by commas (EPA text), trimmed like
// SplitCsvLine; empty fields are dropped.
std::vector<std::string> SplitTextFields(std::string_view line);

// A number ("1.5", "+2", "1e-3"); "nan" and "inf" are read too, so that the codec can
// reject them at their pointer. nullopt when the field is not a number.
std::optional<double> ParseNumber(std::string_view field);

// Lower-cased ASCII.
std::string AsciiLower(std::string_view text);

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_CSV_H_
