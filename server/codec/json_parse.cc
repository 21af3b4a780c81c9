#include "server/codec/json_parse.h"

#include <string>
#include <vector>

#include "server/codec/json_reader.h"

namespace hevcal::codec {
namespace {

using Json = nlohmann::json;

// A SAX handler that builds the document like nlohmann's own DOM parser and knows, at every
// event, the JSON pointer of the value being read; it refuses duplicate keys and nesting
// deeper than kMaxJsonDepth, and keeps the first error with its pointer.
class DomBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  bool null() { return Value(Json(nullptr)); }
  bool boolean(bool b) { return Value(Json(b)); }
  bool number_integer(number_integer_t n) { return Value(Json(n)); }
  bool number_unsigned(number_unsigned_t n) { return Value(Json(n)); }
  bool number_float(number_float_t n, const string_t&) { return Value(Json(n)); }
  bool string(string_t& s) { return Value(Json(std::move(s))); }
  bool binary(binary_t& b) { return Value(Json::binary(std::move(b))); }

  bool start_object(std::size_t) { return Open(Json::object(), false); }
  bool key(string_t& k) {
    Frame& frame = frames_.back();
    if (frame.value->contains(k)) {
      frame.key = k;
      frame.has_key = true;
      return Fail(Pointer(), "duplicate key \"" + k + "\" (each key may appear once in an object)");
    }
    frame.key = std::move(k);
    frame.has_key = true;
    return true;
  }
  bool end_object() { return Close(); }
  bool start_array(std::size_t) { return Open(Json::array(), true); }
  bool end_array() { return Close(); }

  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    std::string reason = Describe(e.what());
    if (e.id == 406) reason = "not finite: a number too large for a double (" + reason + ")";
    return Fail(Pointer(), "invalid JSON: " + reason);
  }

  Json& root() { return root_; }
  const Status& status() const { return status_; }

 private:
  struct Frame {
    Json* value;
    bool array;
    std::string key;       // objects: the key whose value is being read
    bool has_key = false;  // objects: a key was read and its value not yet
  };

  // nlohmann: "[json.exception.parse_error.101] parse error at line 1, column 9: syntax
  // error while parsing value - invalid literal; last read: '1,N'". Keep it after "] ".
  static std::string Describe(const std::string& what) {
    const std::size_t at = what.find("] ");
    return at == std::string::npos ? what : what.substr(at + 2);
  }

  // The pointer of the value being read (of the innermost container between its values).
  // An outer container's current member is the inner container, already placed: its last
  // element, or its last key.
  std::string Pointer() const {
    std::string p;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      const bool innermost = i + 1 == frames_.size();
      if (f.array) {
        p += "/" + std::to_string(innermost ? f.value->size() : f.value->size() - 1);
      } else if (!innermost || f.has_key) {
        p += "/" + PointerEscape(f.key);
      }
    }
    return p.empty() ? "/" : p;
  }

  bool Fail(const std::string& pointer, const std::string& reason) {
    if (status_.ok()) status_ = Status::FieldError(pointer, reason);
    return false;
  }

  // Places `value` where the parser is; returns where it now lives.
  Json* Place(Json&& value) {
    if (frames_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Frame& frame = frames_.back();
    if (frame.array) {
      frame.value->push_back(std::move(value));
      return &frame.value->back();
    }
    Json& slot = (*frame.value)[frame.key];
    slot = std::move(value);
    frame.has_key = false;
    return &slot;
  }

  bool Value(Json&& value) {
    Place(std::move(value));
    return true;
  }

  bool Open(Json&& container, bool array) {
    if (frames_.size() >= kMaxJsonDepth) {
      return Fail(Pointer(), "invalid JSON: nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    Json* placed = Place(std::move(container));
    frames_.push_back({placed, array, {}, false});
    return true;
  }

  bool Close() {
    frames_.pop_back();
    if (!frames_.empty() && !frames_.back().array) frames_.back().has_key = false;
    return true;
  }

  Json root_;
  std::vector<Frame> frames_;
  Status status_;
};

}  // namespace

Result<nlohmann::json> ParseJson(std::string_view text) {
  DomBuilder builder;
  bool ok = false;
  try {
    ok = nlohmann::json::sax_parse(text, &builder);
  } catch (const nlohmann::json::exception& e) {
    // sax_parse reports errors through parse_error(); anything else is unexpected input.
    return Status::FieldError("/", std::string("invalid JSON: ") + e.what());
  }
  if (!ok || !builder.status().ok()) {
    if (!builder.status().ok()) return builder.status();
    return Status::FieldError("/", "invalid JSON");
  }
  return std::move(builder.root());
}

}  // namespace hevcal::codec
