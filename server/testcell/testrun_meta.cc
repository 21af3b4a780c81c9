#include "server/testcell/testrun_meta.h"

#include "server/codec/json_reader.h"
#include "server/codec/unit_text.h"
#include "server/testcell/measured_file.h"

namespace hevcal::testcell {
namespace {

using codec::ObjectReader;

std::string KnownKeys() {
  std::string s = std::string(kTimeKey);
  for (int i = 0; i < kSignalCount; ++i) s += ", " + std::string(SignalName(static_cast<Signal>(i)));
  return s;
}

bool KnownKey(const std::string& key) { return key == kTimeKey || SignalFromName(key).has_value(); }

bool IsReference(const Json& j) {
  if (j.is_string()) return !j.get<std::string>().empty();
  if (!j.is_object() || !j.contains("name") || !j["name"].is_string()) return false;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() != "name" && it.key() != "version") return false;
  }
  return !j.contains("version") || (j["version"].is_number_integer() && j["version"].get<long long>() >= 1);
}

}  // namespace

Result<TestRunMeta> TestRunMetaFromJson(const Json& j) {
  TestRunMeta m;
  ObjectReader r(j, "");
  if (!r.ok()) return r.Finish();
  for (const char* key : {"calibration", "vehicle"}) {
    if (const Json* v = r.Raw(key)) {
      if (!IsReference(*v)) {
        r.Fail(key, "expected a name or {\"name\": ..., \"version\": N}");
      } else {
        (std::string(key) == "calibration" ? m.calibration : m.vehicle) = *v;
      }
    }
  }
  if (const Json* c = r.Raw("cycle")) {
    if (!(c->is_string() && !c->get<std::string>().empty()) && !c->is_object()) {
      r.Fail("cycle", "expected a cycle name or an inline cycle object");
    } else {
      m.cycle = *c;
    }
  }
  m.initial_soc_pct = r.OptNumber("initial_soc_pct");
  if (m.initial_soc_pct && !(*m.initial_soc_pct >= 0 && *m.initial_soc_pct <= 100)) {
    r.Fail("initial_soc_pct", "must be within 0-100");
  }
  m.time_offset_s = r.OptNumber("time_offset_s");
  if (const Json* ch = r.Raw("channels")) {
    if (!ch->is_object()) {
      r.Fail("channels", "expected an object {signal: channel name}");
    } else {
      for (auto it = ch->begin(); it != ch->end(); ++it) {
        const std::string pointer = "/channels/" + codec::PointerEscape(it.key());
        if (!KnownKey(it.key())) {
          r.FailStatus(Status::FieldError(pointer, "unknown signal (known: " + KnownKeys() + ")"));
        } else if (it->is_null()) {
          m.channels[it.key()] = "";
        } else if (!it->is_string() || it->get<std::string>().empty()) {
          r.FailStatus(Status::FieldError(pointer, "expected the file's channel name (a string) or null"));
        } else {
          m.channels[it.key()] = it->get<std::string>();
        }
      }
    }
  }
  if (const Json* u = r.Raw("units")) {
    if (!u->is_object()) {
      r.Fail("units", "expected an object {signal: unit}");
    } else {
      for (auto it = u->begin(); it != u->end(); ++it) {
        const std::string pointer = "/units/" + codec::PointerEscape(it.key());
        if (!KnownKey(it.key())) {
          r.FailStatus(Status::FieldError(pointer, "unknown signal (known: " + KnownKeys() + ")"));
        } else if (!it->is_string()) {
          r.FailStatus(Status::FieldError(pointer, "expected a unit such as \"km/h\""));
        } else {
          const Status s = CheckUnitFor(it.key(), it->get<std::string>());
          if (!s.ok()) {
            r.FailStatus(Status::FieldError(pointer, s.message()));
          } else {
            m.units[it.key()] = it->get<std::string>();
          }
        }
      }
    }
  }
  r.Object("emissions_g", false, [&](ObjectReader& e) {
    EmissionTotals t;
    t.hc_g = e.Number("hc");
    t.co_g = e.Number("co");
    t.co2_g = e.Number("co2");
    for (const auto& [key, v] : {std::pair{"hc", t.hc_g}, std::pair{"co", t.co_g}, std::pair{"co2", t.co2_g}}) {
      if (v < 0) e.Fail(key, "must be >= 0 (grams over the test)");
    }
    m.emissions_g = t;
  });
  m.test_cell = r.StringOr("test_cell", "");
  m.date = r.StringOr("date", "");
  m.driver = r.StringOr("driver", "");
  m.notes = r.StringOr("notes", "");
  r.Object("ambient", false, [&](ObjectReader& a) {
    m.ambient.temperature_c = a.OptNumber("temperature_c");
    m.ambient.pressure_kpa = a.OptNumber("pressure_kpa");
    m.ambient.relative_humidity_pct = a.OptNumber("relative_humidity_pct");
  });
  m.format = r.StringOr("format", "");
  if (!m.format.empty() && m.format != "csv" && m.format != "mf4") r.Fail("format", "expected \"csv\" or \"mf4\"");
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  return m;
}

Json TestRunMetaToJson(const TestRunMeta& m) {
  Json j = Json::object();
  if (!m.calibration.is_null()) j["calibration"] = m.calibration;
  if (!m.vehicle.is_null()) j["vehicle"] = m.vehicle;
  if (!m.cycle.is_null()) j["cycle"] = m.cycle;
  if (m.initial_soc_pct) j["initial_soc_pct"] = *m.initial_soc_pct;
  if (m.time_offset_s) j["time_offset_s"] = *m.time_offset_s;
  if (!m.channels.empty()) {
    Json ch = Json::object();
    for (const auto& [k, v] : m.channels) ch[k] = v.empty() ? Json(nullptr) : Json(v);
    j["channels"] = ch;
  }
  if (!m.units.empty()) j["units"] = m.units;
  if (m.emissions_g) j["emissions_g"] = {{"hc", m.emissions_g->hc_g}, {"co", m.emissions_g->co_g}, {"co2", m.emissions_g->co2_g}};
  for (const auto& [k, v] : {std::pair{"test_cell", &m.test_cell}, std::pair{"date", &m.date},
                             std::pair{"driver", &m.driver}, std::pair{"notes", &m.notes}, std::pair{"format", &m.format}}) {
    if (!v->empty()) j[k] = *v;
  }
  Json a = Json::object();
  if (m.ambient.temperature_c) a["temperature_c"] = *m.ambient.temperature_c;
  if (m.ambient.pressure_kpa) a["pressure_kpa"] = *m.ambient.pressure_kpa;
  if (m.ambient.relative_humidity_pct) a["relative_humidity_pct"] = *m.ambient.relative_humidity_pct;
  if (!a.empty()) j["ambient"] = a;
  return j;
}

}  // namespace hevcal::testcell
