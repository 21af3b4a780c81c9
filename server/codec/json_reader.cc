#include "server/codec/json_reader.h"

#include <cmath>
#include <cstdint>
#include <limits>

namespace hevcal::codec {

std::string JsonTypeName(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array";
    case Json::value_t::string: return "a string";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

std::string PointerEscape(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

ObjectReader::ObjectReader(const Json& object, std::string pointer) : object_(object), pointer_(std::move(pointer)) {
  if (!object_.is_object()) {
    status_ = Status::FieldError(pointer_.empty() ? "/" : pointer_, "expected an object, got " + JsonTypeName(object_));
  }
}

bool ObjectReader::Has(const std::string& key) const { return object_.is_object() && object_.contains(key); }

const Json* ObjectReader::Get(const std::string& key, bool required) {
  read_.insert(key);
  if (!object_.is_object()) return nullptr;
  auto it = object_.find(key);
  if (it == object_.end()) {
    if (required) Fail(key, "missing");
    return nullptr;
  }
  return &*it;
}

const Json* ObjectReader::Raw(const std::string& key) { return Get(key, false); }

void ObjectReader::Fail(const std::string& key, const std::string& reason) {
  status_.Update(Status::FieldError(PointerTo(key), reason));
}

void ObjectReader::FailStatus(const Status& s) { status_.Update(s); }

std::optional<double> ObjectReader::OptNumber(const std::string& key) {
  const Json* j = Get(key, false);
  if (!j) return std::nullopt;
  if (!j->is_number()) {
    Fail(key, "expected a number, got " + JsonTypeName(*j));
    return std::nullopt;
  }
  const double v = j->get<double>();
  if (!std::isfinite(v)) {
    Fail(key, "not finite");
    return std::nullopt;
  }
  return v;
}

double ObjectReader::Number(const std::string& key) {
  if (!Has(key)) {
    Get(key, true);
    return 0.0;
  }
  return OptNumber(key).value_or(0.0);
}

std::optional<int> ObjectReader::OptInteger(const std::string& key) {
  const Json* j = Get(key, false);
  if (!j) return std::nullopt;
  if (!j->is_number_integer()) {
    Fail(key, "expected an integer, got " + JsonTypeName(*j));
    return std::nullopt;
  }
  const bool fits = j->is_number_unsigned()
                        ? j->get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                        : j->get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                              j->get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!fits) {
    Fail(key, "integer out of range");
    return std::nullopt;
  }
  return j->get<int>();
}

int ObjectReader::Integer(const std::string& key) {
  if (!Has(key)) {
    Get(key, true);
    return 0;
  }
  return OptInteger(key).value_or(0);
}

bool ObjectReader::BoolOr(const std::string& key, bool fallback) {
  const Json* j = Get(key, false);
  if (!j) return fallback;
  if (!j->is_boolean()) {
    Fail(key, "expected true or false, got " + JsonTypeName(*j));
    return fallback;
  }
  return j->get<bool>();
}

std::string ObjectReader::String(const std::string& key) {
  const Json* j = Get(key, true);
  if (!j) return {};
  if (!j->is_string()) {
    Fail(key, "expected a string, got " + JsonTypeName(*j));
    return {};
  }
  return j->get<std::string>();
}

std::string ObjectReader::StringOr(const std::string& key, std::string fallback) {
  if (!Has(key)) {
    read_.insert(key);
    return fallback;
  }
  return String(key);
}

std::optional<std::vector<double>> ObjectReader::ReadNumbers(const Json& arr, const std::string& pointer,
                                                             const std::function<double(double)>& convert) {
  if (!arr.is_array()) {
    FailStatus(Status::FieldError(pointer, "expected an array of numbers, got " + JsonTypeName(arr)));
    return std::nullopt;
  }
  std::vector<double> out;
  out.reserve(arr.size());
  for (size_t i = 0; i < arr.size(); ++i) {
    const Json& e = arr[i];
    if (!e.is_number()) {
      FailStatus(Status::FieldError(pointer + "/" + std::to_string(i), "expected a number, got " + JsonTypeName(e)));
      return std::nullopt;
    }
    const double v = e.get<double>();
    if (!std::isfinite(v)) {
      FailStatus(Status::FieldError(pointer + "/" + std::to_string(i), "not finite"));
      return std::nullopt;
    }
    out.push_back(convert ? convert(v) : v);
  }
  return out;
}

std::vector<double> ObjectReader::Numbers(const std::string& key, const std::function<double(double)>& convert) {
  const Json* j = Get(key, true);
  if (!j) return {};
  return ReadNumbers(*j, PointerTo(key), convert).value_or(std::vector<double>());
}

std::vector<double> ObjectReader::OptNumbers(const std::string& key, const std::function<double(double)>& convert) {
  const Json* j = Get(key, false);
  if (!j) return {};
  return ReadNumbers(*j, PointerTo(key), convert).value_or(std::vector<double>());
}

std::vector<std::vector<double>> ObjectReader::Grid(const std::string& key,
                                                    const std::function<double(double)>& convert) {
  std::vector<std::vector<double>> out;
  const Json* j = Get(key, true);
  if (!j) return out;
  if (!j->is_array()) {
    Fail(key, "expected an array of rows, got " + JsonTypeName(*j));
    return out;
  }
  for (size_t i = 0; i < j->size(); ++i) {
    std::optional<std::vector<double>> row = ReadNumbers((*j)[i], PointerTo(key) + "/" + std::to_string(i), convert);
    if (!row) return {};
    out.push_back(std::move(*row));
  }
  return out;
}

void ObjectReader::Object(const std::string& key, bool required, const std::function<void(ObjectReader&)>& fn) {
  const Json* j = Get(key, required);
  if (!j) return;
  ObjectReader sub(*j, PointerTo(key));
  if (sub.ok()) fn(sub);
  FailStatus(sub.Finish());
}

Status ObjectReader::Finish() {
  Status status = status_;
  if (!object_.is_object()) return status;
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (!read_.count(it.key())) status.Update(Status::FieldError(PointerTo(it.key()), "unknown field"));
  }
  return status;
}

}  // namespace hevcal::codec
