// ObjectReader: reads one JSON object field by field, with JSON-pointer error messages.
//
// Getters record every error as a field issue ("/fuel_gps/3/7: expected a number, got
// null", "/mass_kg: missing"; the first one recorded is the primary) and return a default,
// so a parser reads every field in a row and checks Finish() once, which reports all of
// them together; Finish() also rejects fields nobody asked for ("/fuel_gsp: unknown
// field"), which catches typos in hand-written files. An array stops at its first bad
// element (one issue per array).
//
// Thread-compatible.
#ifndef HEVCAL_SERVER_CODEC_JSON_READER_H_
#define HEVCAL_SERVER_CODEC_JSON_READER_H_

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/status.h"

namespace hevcal::codec {

using Json = nlohmann::json;

// A JSON type name for messages: "null", "a string", "an object"...
std::string JsonTypeName(const Json& j);
// Escapes a key for use in a JSON pointer (RFC 6901).
std::string PointerEscape(const std::string& key);

class ObjectReader {
 public:
  // `pointer` is where the object sits ("" for the document root, "/engine" inside).
  ObjectReader(const Json& object, std::string pointer);

  bool Has(const std::string& key) const;
  const Json* Raw(const std::string& key);  // marks the key as read; nullptr when absent

  double Number(const std::string& key);                                  // required
  std::optional<double> OptNumber(const std::string& key);
  double NumberOr(const std::string& key, double fallback) { return OptNumber(key).value_or(fallback); }
  int Integer(const std::string& key);
  std::optional<int> OptInteger(const std::string& key);
  bool BoolOr(const std::string& key, bool fallback);
  std::string String(const std::string& key);                             // required
  std::string StringOr(const std::string& key, std::string fallback);
  // Arrays of numbers, each value passed through `convert` (e.g. rpm → rad/s).
  std::vector<double> Numbers(const std::string& key, const std::function<double(double)>& convert = {});
  std::vector<double> OptNumbers(const std::string& key, const std::function<double(double)>& convert = {});
  std::vector<std::vector<double>> Grid(const std::string& key, const std::function<double(double)>& convert = {});
  // Nested object: `fn` reads it with its own reader (pointer extended by the key).
  void Object(const std::string& key, bool required, const std::function<void(ObjectReader&)>& fn);

  // Records an error at a key of this object (after those recorded before).
  void Fail(const std::string& key, const std::string& reason);
  void FailStatus(const Status& s);
  // False once any error was recorded.
  bool ok() const { return status_.ok(); }
  std::string PointerTo(const std::string& key) const { return pointer_ + "/" + PointerEscape(key); }

  // Every recorded error and then every unknown field, as one Status; or OK.
  Status Finish();

 private:
  const Json* Get(const std::string& key, bool required);
  // The numbers, or nullopt after recording why not.
  std::optional<std::vector<double>> ReadNumbers(const Json& arr, const std::string& pointer,
                                                 const std::function<double(double)>& convert);

  const Json& object_;
  std::string pointer_;
  std::set<std::string> read_;
  Status status_;
};

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_JSON_READER_H_
