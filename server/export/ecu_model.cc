#include "server/export/ecu_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace hevcal::exports::internal {
namespace {

using codec::EcuType;
using codec::Encoding;

std::string Text(double x) { return hevcal::FormatNumber(x); }

// raw for one physical value; an error naming the label and the profile entry.
Result<double> Quantize(double physical, const Encoding& e, const std::string& label, const std::string& pointer,
                        const std::string& what) {
  const double raw = (physical - e.conversion.offset) / e.conversion.factor;
  double q = raw;
  if (codec::EcuTypeIsInteger(e.type)) {
    q = std::round(raw);
  } else if (e.type == EcuType::kFloat32) {
    if (std::fabs(raw) <= codec::EcuTypeMax(EcuType::kFloat32)) q = static_cast<double>(static_cast<float>(raw));
  }
  if (!std::isfinite(q) || q < codec::EcuTypeMin(e.type) || q > codec::EcuTypeMax(e.type)) {
    return Status::FieldError(pointer, label + " holds " + Text(physical) + " " + e.unit + what + ": raw " + Text(raw) +
                                           " is outside " + std::string(codec::EcuTypeName(e.type)) + " " +
                                           Text(codec::EcuTypeMin(e.type)) + ".." + Text(codec::EcuTypeMax(e.type)) +
                                           " (physical = raw * " + Text(e.conversion.factor) + " + " +
                                           Text(e.conversion.offset) + ")");
  }
  return q;
}

double Written(double raw, const Encoding& e) {
  return e.conversion.identity() ? raw : raw * e.conversion.factor + e.conversion.offset;
}

Encoding WithUnit(Encoding e, const std::string& unit) {
  if (e.unit.empty()) e.unit = unit;
  return e;
}

// Tracks the largest |written - exact| per profile entry.
class ErrorTracker {
 public:
  void Add(const std::string& entry, const std::string& label, const std::string& unit, double exact, double written) {
    auto [it, inserted] = index_.emplace(entry, errors_.size());
    if (inserted) errors_.push_back({entry, 0, label, unit});
    QuantizationError& e = errors_[it->second];
    const double err = std::fabs(written - exact);
    if (err > e.max_error) {
      e.max_error = err;
      e.label = label;
      e.unit = unit;
    }
  }
  std::vector<QuantizationError> Take() { return std::move(errors_); }

 private:
  std::map<std::string, size_t> index_;
  std::vector<QuantizationError> errors_;
};

Status QuantizeAll(const std::vector<double>& exact, const Encoding& e, const std::string& label,
                   const std::string& pointer, const std::vector<bool>& never, std::vector<double>& raw,
                   std::vector<double>& written, ErrorTracker& tracker, const std::string& entry) {
  raw.clear();
  written.clear();
  for (size_t i = 0; i < exact.size(); ++i) {
    const bool is_never = !never.empty() && never[i];
    HEVCAL_ASSIGN_OR_RETURN(const double r, Quantize(exact[i], e, label, pointer, is_never ? " (never shifts)" : ""));
    raw.push_back(r);
    written.push_back(Written(r, e));
    tracker.Add(entry, label, e.unit, exact[i], written.back());
  }
  return Status::Ok();
}

std::uint64_t AlignUp(std::uint64_t x, std::uint64_t a) { return (x + a - 1) / a * a; }

const char* EntryOf(TableKind kind) {
  switch (kind) {
    case TableKind::kGearMap: return "tables/gear_map";
    case TableKind::kUpshift: return "tables/upshift";
    case TableKind::kDownshift: return "tables/downshift";
    case TableKind::kParameter: return "parameters";
  }
  return "parameters";
}

}  // namespace

std::uint64_t AxisSize(const EcuAxis& a) {
  return a.exact.size() * static_cast<std::uint64_t>(codec::EcuTypeSize(a.encoding.type));
}

std::uint64_t ObjectSize(const EcuModel& m, const EcuObject& o) {
  std::uint64_t size = 0;
  for (int index : {o.x_axis, o.y_axis}) {
    if (index < 0 || m.axes[index].shared) continue;
    const auto& a = m.axes[index];
    size = AlignUp(size, static_cast<std::uint64_t>(codec::EcuTypeSize(a.encoding.type))) + AxisSize(a);
  }
  const auto element = static_cast<std::uint64_t>(codec::EcuTypeSize(o.encoding.type));
  return AlignUp(size, element) + o.nx * o.ny * element;
}

std::string EcuModel::QuantizationSummary() const {
  const QuantizationError* largest = nullptr;
  std::string parts;
  for (const QuantizationError& e : errors) {
    if (largest == nullptr || e.max_error > largest->max_error) largest = &e;
    if (e.max_error > 0) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.3g", e.max_error);
      parts += std::string(parts.empty() ? "" : ", ") + e.entry + " " + buf + " " + e.unit;
    }
  }
  if (largest == nullptr || largest->max_error == 0) {
    return "none: every value is held exactly by its data type (largest error 0)";
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3g", largest->max_error);
  return std::string("largest error ") + buf + " " + largest->unit + " at " + largest->label + " (" + largest->entry +
         "); per entry: " + parts + "; values are written as the ECU holds them (raw * factor + offset)";
}

Result<EcuModel> BuildEcuModel(const CalibrationExport& c, const ExportTables& t, const codec::LabelProfile& p) {
  EcuModel m;
  m.profile = &p;
  m.soc_dependent = t.soc_dependent;
  m.map_per_line = t.soc_dependent && p.shift_line_layout == codec::ShiftLineLayout::kMapPerLine;
  m.never_kph = p.never_shift_kph;
  m.addressed = p.base_address.has_value();
  ErrorTracker tracker;

  if (!t.speed_kph.empty() && !(m.never_kph > t.speed_kph.back())) {
    return Status::FieldError("/never_shift_kph", "the never-shift speed " + Text(m.never_kph) +
                                                      " km/h must be above every grid speed (the top is " +
                                                      Text(t.speed_kph.back()) + " km/h): it is read as +infinity");
  }

  // Axes.
  const struct {
    AxisKey key;
    const char* name;
    const codec::AxisProfile* profile;
    const std::vector<double>* points;
    const char* unit;
    const char* long_name;
  } axes[] = {{AxisKey::kApp, "app", &p.app, &t.app_pct, "%", "Accelerator pedal position"},
              {AxisKey::kSpeed, "speed", &p.speed, &t.speed_kph, "km/h", "Vehicle speed"},
              {AxisKey::kSoc, "soc", &p.soc, &t.soc_pct, "%", "State of charge (the SOC layers)"}};
  for (const auto& a : axes) {
    EcuAxis& axis = m.axes[static_cast<int>(a.key)];
    axis.key = a.key;
    axis.name = a.name;
    axis.shared = a.profile->shared;
    axis.label = a.profile->label;
    axis.long_name = a.profile->long_name.empty() ? a.long_name : a.profile->long_name;
    axis.encoding = WithUnit(a.profile->encoding, a.unit);
    axis.address = a.profile->address;
    axis.exact = *a.points;
    const std::string pointer = std::string("/axes/") + a.name;
    HEVCAL_RETURN_IF_ERROR(QuantizeAll(axis.exact, axis.encoding, axis.shared ? axis.label : pointer.substr(1), pointer,
                                       {}, axis.raw, axis.written, tracker, pointer.substr(1)));
    for (size_t i = 1; i < axis.raw.size(); ++i) {
      if (!(axis.raw[i] > axis.raw[i - 1])) {
        return Status::FieldError(pointer + "/conversion",
                                  std::string(a.name) + " points " + Text(axis.exact[i - 1]) + " and " +
                                      Text(axis.exact[i]) + " " + axis.encoding.unit + " become the same raw value " +
                                      Text(axis.raw[i]) + " in " + std::string(codec::EcuTypeName(axis.encoding.type)) +
                                      ": an axis must stay strictly increasing");
      }
    }
  }

  // Parameters.
  for (size_t i = 0; i < c.params.size(); ++i) {
    const ExportScalar& s = c.params[i];
    const auto entry = p.parameters.find(s.name);
    if (entry == p.parameters.end() && p.omit_other_parameters) continue;
    EcuObject o;
    o.kind = ObjectKind::kValue;
    o.table = TableKind::kParameter;
    o.param_name = s.name;
    o.function = p.param_function;
    if (entry != p.parameters.end()) {
      o.profile_pointer = "/parameters/" + s.name;
      o.label = entry->second.label.empty() ? Identifier(s.name) : entry->second.label;
      o.long_name = entry->second.long_name;
      o.encoding = WithUnit(entry->second.encoding, s.unit);
      o.address = entry->second.address;
    } else {
      o.profile_pointer = "/default_parameter";
      o.label = Identifier(s.name);
      o.encoding = WithUnit(p.default_parameter, s.unit);
    }
    if (o.long_name.empty()) o.long_name = s.description.empty() ? s.name : s.description;
    o.exact = {s.value};
    HEVCAL_RETURN_IF_ERROR(
        QuantizeAll(o.exact, o.encoding, o.label, o.profile_pointer, {}, o.raw, o.written, tracker, "parameters"));
    m.objects.push_back(std::move(o));
  }

  // Tables.
  auto table_object = [&](TableKind kind, const codec::TableProfile& tp, const std::string& pointer, int from, int to,
                          std::optional<size_t> layer, const std::string& default_long_name) {
    EcuObject o;
    o.table = kind;
    o.function = p.shift_function;
    o.profile_pointer = pointer;
    o.from_gear = from;
    o.to_gear = to;
    o.layer = layer;
    std::string soc_text, suffix;
    if (layer) {
      suffix = LayerSuffix(t, *layer);
      soc_text = suffix.empty() ? FormatNumber(t.soc_pct[*layer], 3) : suffix.substr(4);
      for (char& ch : soc_text) {
        if (ch == '.') ch = 'p';
      }
    }
    o.label = codec::ExpandLabel(tp.label, from, to, soc_text, suffix);
    o.long_name =
        tp.long_name.empty() ? default_long_name : codec::ExpandLabel(tp.long_name, from, to, soc_text, suffix);
    o.encoding = WithUnit(tp.encoding, kind == TableKind::kGearMap ? "-" : "km/h");
    return o;
  };
  // The upshift and downshift object of pair k: a curve of `layer`, or (no layer) a map over
  // all SOC layers.
  const auto shift_line = [&](int k, bool up, std::optional<size_t> layer) {
    const int from = up ? k : k + 1;
    const int to = up ? k + 1 : k;
    EcuObject o = table_object(up ? TableKind::kUpshift : TableKind::kDownshift, up ? p.upshift : p.downshift,
                               up ? "/tables/upshift" : "/tables/downshift", from, to, layer,
                               std::string(up ? "Upshift " : "Downshift ") + std::to_string(from) + "->" +
                                   std::to_string(to) + " speed over APP" +
                                   (layer ? LayerText(t, *layer) : std::string(" and SOC")));
    o.kind = layer ? ObjectKind::kCurve : ObjectKind::kMap;
    o.x_axis = static_cast<int>(AxisKey::kApp);
    o.nx = t.app_pct.size();
    if (!layer) {
      o.y_axis = static_cast<int>(AxisKey::kSoc);
      o.ny = t.soc_pct.size();
    }
    for (size_t l = 0; l < t.soc_pct.size(); ++l) {
      if (layer && *layer != l) continue;
      for (double v : (up ? t.upshift_kph : t.downshift_kph)[l][static_cast<size_t>(k - 1)]) {
        o.never.push_back(std::isnan(v));
        o.exact.push_back(std::isnan(v) ? m.never_kph : v);
      }
    }
    m.objects.push_back(std::move(o));
  };
  for (size_t l = 0; l < t.soc_pct.size(); ++l) {
    EcuObject gm = table_object(TableKind::kGearMap, p.gear_map, "/tables/gear_map", 0, 0, l, GearMapLongName(t, l));
    gm.kind = ObjectKind::kMap;
    gm.x_axis = static_cast<int>(AxisKey::kSpeed);
    gm.y_axis = static_cast<int>(AxisKey::kApp);
    gm.nx = t.speed_kph.size();
    gm.ny = t.app_pct.size();
    for (const auto& row : t.gear_map[l]) {
      for (int g : row) gm.exact.push_back(g);
    }
    m.objects.push_back(std::move(gm));
    for (int k = 1; k <= t.pairs() && !m.map_per_line; ++k) {
      shift_line(k, true, l);
      shift_line(k, false, l);
    }
  }
  for (int k = 1; k <= t.pairs() && m.map_per_line; ++k) {
    shift_line(k, true, std::nullopt);
    shift_line(k, false, std::nullopt);
  }
  for (EcuObject& o : m.objects) {
    if (o.table == TableKind::kParameter) continue;
    HEVCAL_RETURN_IF_ERROR(QuantizeAll(o.exact, o.encoding, o.label, o.profile_pointer, o.never, o.raw, o.written,
                                       tracker, EntryOf(o.table)));
    for (int index : {o.x_axis, o.y_axis}) {
      if (index >= 0 && m.axes[index].shared) m.axes[index].used = true;
    }
  }

  // Labels: legal and distinct.
  std::map<std::string, std::string> seen;
  auto claim = [&](const std::string& label, const std::string& pointer) -> Status {
    if (auto problem = codec::LabelProblem(label)) {
      return Status::FieldError(pointer, "label '" + label + "' " + *problem);
    }
    const auto [it, inserted] = seen.emplace(label, pointer);
    if (!inserted) return Status::FieldError(pointer, "label '" + label + "' is also made by " + it->second);
    return Status::Ok();
  };
  for (const EcuAxis& a : m.axes) {
    if (a.shared && a.used) HEVCAL_RETURN_IF_ERROR(claim(a.label, "/axes/" + a.name + "/label"));
  }
  for (const EcuObject& o : m.objects) HEVCAL_RETURN_IF_ERROR(claim(o.label, o.profile_pointer + "/label"));

  // Addresses: pinned ones stay, the others follow the base address in file order; tables
  // follow the first object of their family. Nothing may overlap.
  std::uint64_t next = p.base_address.value_or(0);
  std::map<std::string, std::uint64_t> family_next;  // profile pointer -> next address of a table family
  struct Span {
    std::uint64_t begin, end;
    std::string label;
  };
  std::vector<Span> spans;
  auto place = [&](std::optional<std::uint64_t>& address, std::uint64_t size, std::uint64_t align,
                   const std::string& label, const std::string& family) {
    if (!family.empty()) {
      const auto it = family_next.find(family);
      if (it != family_next.end()) address = AlignUp(it->second, align);
    }
    if (!address && m.addressed) {
      next = AlignUp(next, align);
      address = next;
      next += size;
    }
    if (address) {
      spans.push_back({*address, *address + size, label});
      if (!family.empty()) family_next[family] = *address + size;
    }
  };
  for (EcuAxis& a : m.axes) {
    if (!a.shared || !a.used) continue;
    place(a.address, AxisSize(a), static_cast<std::uint64_t>(codec::EcuTypeSize(a.encoding.type)), a.label, "");
  }
  for (EcuObject& o : m.objects) {
    const codec::TableProfile* tp = o.table == TableKind::kGearMap    ? &p.gear_map
                                    : o.table == TableKind::kUpshift  ? &p.upshift
                                    : o.table == TableKind::kDownshift ? &p.downshift
                                                                       : nullptr;
    // A table family whose first object is pinned lies contiguously from there.
    const bool pinned_family = tp != nullptr && tp->address.has_value();
    if (pinned_family && !family_next.count(o.profile_pointer)) o.address = tp->address;
    place(o.address, ObjectSize(m, o), 8, o.label, pinned_family ? o.profile_pointer : "");
  }
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.begin < b.begin; });
  for (size_t i = 1; i < spans.size(); ++i) {
    if (spans[i].begin < spans[i - 1].end) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), "%s at 0x%llX overlaps %s (0x%llX..0x%llX)", spans[i].label.c_str(),
                    static_cast<unsigned long long>(spans[i].begin), spans[i - 1].label.c_str(),
                    static_cast<unsigned long long>(spans[i - 1].begin),
                    static_cast<unsigned long long>(spans[i - 1].end));
      return Status::FieldError("/memory", buf);
    }
  }
  if (!spans.empty() && spans.back().end > 0x100000000ull) {
    return Status::FieldError("/memory/base_address", "the objects end beyond the 32-bit address space");
  }
  m.errors = tracker.Take();
  return m;
}

}  // namespace hevcal::exports::internal
