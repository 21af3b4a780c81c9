// A C++ struct as a JSON object, from one declarative list of fields: the same list reads
// a request (every field error at once), writes its canonical JSON, and gives its JSON
// Schema (for OpenAPI), so the three cannot drift. The typed job requests, inputs and
// results (server/jobs/) are declared with it.
//
//   StructCodec<SimulateRequest> codec;
//   codec.Member("cycle", &SimulateRequest::cycle, CycleReferenceType(), Required(), "the cycle")
//        .Member("initial_soc_pct", &SimulateRequest::initial_soc_pct,
//                NumberType(0, 100, "expected a number between 0 and 100 (exclusive)"),
//                Optional(), "initial SOC, %");
//
// Reading: a non-object is one error; then every member that is not in the list
// ("/x: unknown field", in key order), then each field in list order: a required field
// that is absent is an error (its message is the field's), an optional one keeps the
// struct's default (null counts as absent where the field says so). Every error is kept
// (Status::FieldErrors), the first one found is the primary.
// Writing: every field in list order; an optional field whose value is "unset" (an empty
// std::optional) is left out. The canonical JSON reads back to an equal struct.
// Schema: {"type": "object", "properties": {...}, "required": [...],
// "additionalProperties": false}, each property with its description.
//
// ValueType<M> says how a value of type M travels: read (with the pointer of the value),
// write and schema. Factories for the common ones are below; a codec can supply its own.
//
// StructCodec is immutable once built; safe to share across threads.
#ifndef HEVCAL_SERVER_CODEC_STRUCT_JSON_H_
#define HEVCAL_SERVER_CODEC_STRUCT_JSON_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "server/codec/json_reader.h"

namespace hevcal::codec {

template <typename M>
struct ValueType {
  // Reads a present value at `pointer` into `out`; an error Status names the pointer.
  std::function<Status(const Json& value, const std::string& pointer, M& out)> read;
  std::function<Json(const M& value)> write;
  Json schema = Json::object();
};

// How a field may be absent.
struct Presence {
  bool required = false;
  std::string missing_message = "missing";  // required fields: the error when absent
  bool null_is_absent = true;               // a null value counts as absent
};
inline Presence Required(std::string missing_message = "missing") { return {true, std::move(missing_message), false}; }
inline Presence Optional(bool null_is_absent = true) { return {false, "missing", null_is_absent}; }

template <typename T>
class StructCodec {
 public:
  struct Field {
    std::string name;
    std::string description;
    Presence presence;
    Json schema;
    std::function<Status(const Json& value, const std::string& pointer, T& out)> read;
    std::function<std::optional<Json>(const T& in)> write;
  };

  StructCodec& Add(Field field) {
    fields_.push_back(std::move(field));
    return *this;
  }

  // A member of type M.
  template <typename M>
  StructCodec& Member(std::string name, M T::*member, ValueType<M> type, Presence presence,
                      std::string description) {
    Field f;
    f.name = std::move(name);
    f.description = std::move(description);
    f.presence = std::move(presence);
    f.schema = type.schema;
    f.read = [member, read = type.read](const Json& value, const std::string& pointer, T& out) {
      return read(value, pointer, out.*member);
    };
    f.write = [member, write = type.write](const T& in) -> std::optional<Json> { return write(in.*member); };
    return Add(std::move(f));
  }

  // An optional member of type std::optional<M>: absent (or null) leaves it empty, and an
  // empty one is not written.
  template <typename M>
  StructCodec& Member(std::string name, std::optional<M> T::*member, ValueType<M> type, std::string description) {
    Field f;
    f.name = std::move(name);
    f.description = std::move(description);
    f.presence = Optional();
    f.schema = type.schema;
    f.read = [member, read = type.read](const Json& value, const std::string& pointer, T& out) {
      M parsed{};
      HEVCAL_RETURN_IF_ERROR(read(value, pointer, parsed));
      out.*member = std::move(parsed);
      return Status::Ok();
    };
    f.write = [member, write = type.write](const T& in) -> std::optional<Json> {
      if (!(in.*member)) return std::nullopt;
      return write(*(in.*member));
    };
    return Add(std::move(f));
  }

  // Reads `j` (at `pointer`, "" for a document root) into a copy of `initial`.
  Result<T> Read(const Json& j, const std::string& pointer = "", T initial = T{}) const {
    if (!j.is_object()) {
      return Status::FieldError(pointer.empty() ? "/" : pointer, "expected an object, got " + JsonTypeName(j));
    }
    Status status;
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& key = it.key();
      const bool known = std::any_of(fields_.begin(), fields_.end(), [&](const Field& f) { return f.name == key; });
      if (!known) status.Update(Status::FieldError(pointer + "/" + PointerEscape(key), "unknown field"));
    }
    for (const Field& f : fields_) {
      const std::string at = pointer + "/" + PointerEscape(f.name);
      const auto it = j.find(f.name);
      const bool absent = it == j.end() || (it->is_null() && f.presence.null_is_absent);
      if (absent) {
        if (f.presence.required) status.Update(Status::FieldError(at, f.presence.missing_message));
        continue;
      }
      status.Update(f.read(*it, at, initial));
    }
    if (!status.ok()) return status;
    return initial;
  }

  Json Write(const T& value) const {
    Json j = Json::object();
    for (const Field& f : fields_) {
      if (std::optional<Json> v = f.write(value)) j[f.name] = std::move(*v);
    }
    return j;
  }

  // `extra` properties (e.g. a request's "type") are added as given.
  Json Schema(const Json& extra_properties = Json::object(), const std::vector<std::string>& extra_required = {}) const {
    Json properties = extra_properties;
    Json required = Json::array();
    for (const std::string& r : extra_required) required.push_back(r);
    for (const Field& f : fields_) {
      Json s = f.schema;
      if (!f.description.empty()) s["description"] = f.description;
      properties[f.name] = std::move(s);
      if (f.presence.required) required.push_back(f.name);
    }
    Json schema{{"type", "object"}, {"properties", std::move(properties)}, {"additionalProperties", false}};
    if (!required.empty()) schema["required"] = std::move(required);
    return schema;
  }

  const std::vector<Field>& fields() const { return fields_; }

 private:
  std::vector<Field> fields_;
};

// --- Value types ------------------------------------------------------------------------

inline ValueType<bool> BoolType(std::string wrong_type = "expected true or false") {
  return {[wrong_type](const Json& v, const std::string& p, bool& out) {
            if (!v.is_boolean()) return Status::FieldError(p, wrong_type);
            out = v.get<bool>();
            return Status::Ok();
          },
          [](const bool& v) { return Json(v); }, Json{{"type", "boolean"}}};
}

inline ValueType<std::string> StringType(std::string wrong_type = "expected a string") {
  return {[wrong_type](const Json& v, const std::string& p, std::string& out) {
            if (!v.is_string()) return Status::FieldError(p, wrong_type);
            out = v.get<std::string>();
            return Status::Ok();
          },
          [](const std::string& v) { return Json(v); }, Json{{"type", "string"}}};
}

// Any finite number.
inline ValueType<double> NumberType(std::string message = "expected a number") {
  return {[message](const Json& v, const std::string& p, double& out) {
            if (!v.is_number() || !std::isfinite(v.get<double>())) return Status::FieldError(p, message);
            out = v.get<double>();
            return Status::Ok();
          },
          [](const double& v) { return Json(v); }, Json{{"type", "number"}}};
}

// A number in the open interval (lo, hi).
inline ValueType<double> OpenIntervalType(double lo, double hi, std::string message) {
  return {[lo, hi, message](const Json& v, const std::string& p, double& out) {
            if (!v.is_number() || !(v.get<double>() > lo && v.get<double>() < hi)) return Status::FieldError(p, message);
            out = v.get<double>();
            return Status::Ok();
          },
          [](const double& v) { return Json(v); },
          Json{{"type", "number"}, {"exclusiveMinimum", lo}, {"exclusiveMaximum", hi}}};
}

// A number in the closed interval [lo, hi].
inline ValueType<double> ClosedIntervalType(double lo, double hi, std::string message) {
  return {[lo, hi, message](const Json& v, const std::string& p, double& out) {
            if (!v.is_number() || !(v.get<double>() >= lo && v.get<double>() <= hi)) return Status::FieldError(p, message);
            out = v.get<double>();
            return Status::Ok();
          },
          [](const double& v) { return Json(v); }, Json{{"type", "number"}, {"minimum", lo}, {"maximum", hi}}};
}

// A number >= lo.
inline ValueType<double> AtLeastType(double lo, std::string message) {
  return {[lo, message](const Json& v, const std::string& p, double& out) {
            if (!v.is_number() || !(v.get<double>() >= lo)) return Status::FieldError(p, message);
            out = v.get<double>();
            return Status::Ok();
          },
          [](const double& v) { return Json(v); }, Json{{"type", "number"}, {"minimum", lo}}};
}

// An integer >= lo.
inline ValueType<std::int64_t> IntegerType(std::int64_t lo, std::string message) {
  return {[lo, message](const Json& v, const std::string& p, std::int64_t& out) {
            if (!v.is_number_integer() || v.get<std::int64_t>() < lo) return Status::FieldError(p, message);
            out = v.get<std::int64_t>();
            return Status::Ok();
          },
          [](const std::int64_t& v) { return Json(v); }, Json{{"type", "integer"}, {"minimum", lo}}};
}

// Any JSON object, kept as it is (read by a codec later, once its context is known).
inline ValueType<Json> ObjectType(std::string description_of_contents) {
  return {[](const Json& v, const std::string& p, Json& out) {
            if (!v.is_object()) return Status::FieldError(p, "expected an object, got " + JsonTypeName(v));
            out = v;
            return Status::Ok();
          },
          [](const Json& v) { return v; }, Json{{"type", "object"}, {"description", std::move(description_of_contents)}}};
}

// Any JSON value with a given schema (results that a codec writes: summaries, tables).
inline ValueType<Json> JsonType(Json schema) {
  return {[](const Json& v, const std::string&, Json& out) {
            out = v;
            return Status::Ok();
          },
          [](const Json& v) { return v; }, std::move(schema)};
}

// A struct of its own codec, nested.
template <typename M>
ValueType<M> StructType(const StructCodec<M>& nested) {
  return {[&nested](const Json& v, const std::string& p, M& out) -> Status {
            HEVCAL_ASSIGN_OR_RETURN(out, nested.Read(v, p, out));
            return Status::Ok();
          },
          [&nested](const M& v) { return nested.Write(v); }, nested.Schema()};
}

// A non-empty array of M; `empty_message` for a non-array or an empty one.
template <typename M>
ValueType<std::vector<M>> ArrayType(ValueType<M> item, std::string empty_message) {
  return {[item, empty_message](const Json& v, const std::string& p, std::vector<M>& out) {
            if (!v.is_array() || v.empty()) return Status::FieldError(p, empty_message);
            std::vector<M> values(v.size());
            Status status;
            for (std::size_t i = 0; i < v.size(); ++i) status.Update(item.read(v[i], p + "/" + std::to_string(i), values[i]));
            if (status.ok()) out = std::move(values);
            return status;
          },
          [item](const std::vector<M>& values) {
            Json a = Json::array();
            for (const M& x : values) a.push_back(item.write(x));
            return a;
          },
          Json{{"type", "array"}, {"minItems", 1}, {"items", item.schema}}};
}

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_STRUCT_JSON_H_
