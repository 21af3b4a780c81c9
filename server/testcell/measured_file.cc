#include "server/testcell/measured_file.h"

#include <cmath>
#include <memory>
#include <optional>

#include "server/codec/delimited_text.h"
#include "server/codec/unit_text.h"
#include "server/mdf4/mdf4_reader.h"

namespace hevcal::testcell {
namespace {

using codec::Quantity;

// What each mapping key is measured in, its default unit, its plausible SI range and the
// names it is guessed from (normalized: lower case, '_' for spaces, '-' and '.').
struct KeyInfo {
  std::string_view key;
  std::optional<Quantity> quantity;  // nullopt: gear, a count without unit
  std::string_view default_unit;     // "" = the unit must be known
  double min_si;
  double max_si;
  std::vector<std::string_view> aliases;
};

const std::vector<KeyInfo>& Keys() {
  static const std::vector<KeyInfo> kKeys = {
      {"time", Quantity::kTime, "s", -1e12, 1e12,
       {"time", "time_s", "t", "t_s", "zeit", "timestamp", "time_stamp", "elapsed_time", "test_time", "cycsecs",
        "secs", "seconds"}},
      {"speed", Quantity::kSpeed, "", -2.0, 150.0,
       {"speed", "vehicle_speed", "veh_spd", "vehspd", "vspd", "v_veh", "vehiclespeed", "velocity", "dyno_speed",
        "roll_speed", "actual_speed", "speed_actual", "cycmps"}},
      {"app", Quantity::kFraction, "%", -0.05, 1.5,
       {"app", "accel_pedal", "accelerator_pedal", "accelerator_pedal_position", "pedal", "pedal_position", "aped",
        "acc_pedal", "throttle"}},
      {"gear", std::nullopt, "", -1e9, 1e9,
       {"gear", "current_gear", "actual_gear", "gear_actual", "trans_gear", "gear_position", "gang"}},
      {"engine_speed", Quantity::kAngularSpeed, "", -50.0, 1500.0,
       {"engine_speed", "eng_spd", "engspd", "engine_rpm", "nmot", "n_eng", "n_mot", "rpm"}},
      {"engine_torque", Quantity::kTorque, "", -5000.0, 5000.0,
       {"engine_torque", "eng_trq", "engtrq", "engine_trq", "trq_eng", "torque_engine"}},
      {"fuel_rate", Quantity::kMassFlow, "", -1.0, 100.0,
       {"fuel_rate", "fuel", "fuel_flow", "fuel_mass_flow", "fuel_flow_rate", "fuelrate"}},
      {"motor_speed", Quantity::kAngularSpeed, "", -3000.0, 3000.0,
       {"motor_speed", "mot_spd", "em_speed", "motor_rpm", "n_em"}},
      {"motor_torque", Quantity::kTorque, "", -5000.0, 5000.0, {"motor_torque", "mot_trq", "em_torque", "motor_trq"}},
      {"battery_current", Quantity::kCurrent, "", -5000.0, 5000.0,
       {"battery_current", "ess_current", "hv_current", "bat_current", "batt_current", "i_batt", "pack_current"}},
      {"battery_voltage", Quantity::kVoltage, "", 0.0, 2000.0,
       {"battery_voltage", "ess_voltage", "hv_voltage", "bat_voltage", "batt_voltage", "u_batt", "pack_voltage"}},
      {"soc", Quantity::kFraction, "%", -0.05, 1.05,
       {"soc", "ess_soc", "hv_soc", "battery_soc", "bat_soc", "state_of_charge"}},
      {"hc", Quantity::kMassFlow, "", -1.0, 1000.0, {"hc", "thc", "hc_rate", "thc_rate"}},
      {"co", Quantity::kMassFlow, "", -1.0, 1000.0, {"co", "co_rate"}},
      {"co2", Quantity::kMassFlow, "", -1.0, 1000.0, {"co2", "co2_rate"}},
  };
  return kKeys;
}

const KeyInfo* FindKey(std::string_view key) {
  for (const KeyInfo& k : Keys()) {
    if (k.key == key) return &k;
  }
  return nullptr;
}

std::string Normalize(std::string_view s) {
  std::string out;
  for (char c : s) {
    char l = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (l == ' ' || l == '-' || l == '.') l = '_';
    if (l == '_' && (out.empty() || out.back() == '_')) continue;
    out += l;
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

// The SI factor of `unit` for `info`, or why there is none.
Result<double> Factor(const KeyInfo& info, std::string_view unit, double density_g_per_l) {
  if (!info.quantity) return 1.0;
  const auto scale = codec::ParseUnit(unit);
  if (!scale) return Status::InvalidArgument("unit '" + std::string(unit) + "' is not known");
  if (scale->quantity == *info.quantity) return scale->to_si;
  if (info.key == "fuel_rate" && scale->quantity == Quantity::kVolumeFlow) return scale->to_si * density_g_per_l;
  return Status::InvalidArgument("unit '" + std::string(unit) + "' measures " +
                                 std::string(codec::QuantityName(scale->quantity)) + ", not " +
                                 std::string(codec::QuantityName(*info.quantity)) +
                                 (info.key == "fuel_rate" ? " or volume flow" : ""));
}

std::string Label(const std::string& channel, std::string_view key) {
  return "channel '" + channel + "' (" + std::string(key) + ")";
}

// Valid samples of one channel, as stored in the file, with the position of each.
struct Samples {
  std::vector<double> time_s;
  std::vector<double> values;
  std::vector<size_t> at;  // row or record index
  std::string unit;        // the file's unit ("" when none)
};

class Source {
 public:
  virtual ~Source() = default;
  virtual std::vector<FileChannelInfo> List() const = 0;
  // kNotFound (with the file's channel names) when there is no such channel.
  virtual Result<Samples> Get(const std::string& name) const = 0;
  // "line 12" / "record 7 of DGBLOCK at 0x1a8".
  virtual std::string Where(const std::string& name, size_t at) const = 0;
};

class CsvSource : public Source {
 public:
  static Result<std::unique_ptr<CsvSource>> Create(std::string_view bytes, const TestRunMeta& meta) {
    auto table = codec::ParseDelimitedText(bytes);
    if (!table.ok()) return table.status();
    auto s = std::unique_ptr<CsvSource>(new CsvSource(std::move(table).value()));
    HEVCAL_RETURN_IF_ERROR(s->ResolveTime(meta));
    return s;
  }

  std::vector<FileChannelInfo> List() const override {
    std::vector<FileChannelInfo> out;
    for (const codec::DelimitedColumn& c : t_.columns) out.push_back({c.name, c.unit});
    return out;
  }

  Result<Samples> Get(const std::string& name) const override {
    const int c = t_.Find(name);
    if (c < 0) return Status::NotFound("no column named '" + name + "' (columns: " + Names() + ")");
    HEVCAL_ASSIGN_OR_RETURN(const std::vector<double>* values, t_.Numbers(static_cast<size_t>(c)));
    Samples s;
    s.unit = t_.columns[static_cast<size_t>(c)].unit;
    for (size_t r = 0; r < values->size(); ++r) {
      if (std::isnan((*values)[r])) continue;
      s.time_s.push_back(time_s_[r]);
      s.values.push_back((*values)[r]);
      s.at.push_back(r);
    }
    return s;
  }

  std::string Where(const std::string&, size_t at) const override {
    return "line " + std::to_string(at < t_.row_lines.size() ? t_.row_lines[at] : 0);
  }

  std::string TimeColumn() const { return t_.columns[static_cast<size_t>(time_col_)].name; }
  size_t Rows() const { return time_s_.size(); }
  std::string TimeUnit() const { return time_unit_; }

 private:
  explicit CsvSource(codec::DelimitedTable t) : t_(std::move(t)) {}

  std::string Names() const {
    std::string s;
    for (size_t c = 0; c < t_.columns.size() && c < 12; ++c) s += (c ? ", " : "") + t_.ColumnLabel(c);
    if (t_.columns.size() > 12) s += ", ...";
    return s;
  }

  Status ResolveTime(const TestRunMeta& meta) {
    const auto mapped = meta.channels.find(std::string(kTimeKey));
    if (mapped != meta.channels.end() && !mapped->second.empty()) {
      time_col_ = t_.Find(mapped->second);
      if (time_col_ < 0) {
        return Status::FieldError("/channels/time", "no column named '" + mapped->second + "' (columns: " + Names() + ")");
      }
    } else {
      for (std::string_view alias : FindKey(kTimeKey)->aliases) {
        for (size_t c = 0; c < t_.columns.size() && time_col_ < 0; ++c) {
          const std::string key = Normalize(t_.columns[c].name);
          if (key == alias || Normalize(codec::SplitUnitSuffix(t_.columns[c].name).base) == alias) {
            time_col_ = static_cast<int>(c);
          }
        }
        if (time_col_ >= 0) break;
      }
      if (time_col_ < 0) {
        return Status::InvalidArgument("line " + std::to_string(t_.header_line) +
                                       ": no time column (map channels.time; columns: " + Names() + ")");
      }
    }
    const codec::DelimitedColumn& col = t_.columns[static_cast<size_t>(time_col_)];
    const auto unit_override = meta.units.find(std::string(kTimeKey));
    time_unit_ = unit_override != meta.units.end()      ? unit_override->second
                 : !col.unit.empty()                      ? col.unit
                 : !codec::UnitFromName(col.name).empty() ? codec::UnitFromName(col.name)
                                                          : "s";
    const std::string label = Label(t_.ColumnLabel(static_cast<size_t>(time_col_)), kTimeKey);
    auto factor = Factor(*FindKey(kTimeKey), time_unit_, 1.0);
    if (!factor.ok()) {
      return Status::InvalidArgument("line " + std::to_string(t_.header_line) + ", " + label + ": " +
                                     factor.status().message());
    }
    HEVCAL_ASSIGN_OR_RETURN(const std::vector<double>* t, t_.Numbers(static_cast<size_t>(time_col_)));
    time_s_.resize(t->size());
    for (size_t r = 0; r < t->size(); ++r) {
      if (std::isnan((*t)[r])) return Status::InvalidArgument(Where("", r) + ", " + label + ": missing value");
      time_s_[r] = (*t)[r] * *factor;
      if (!std::isfinite(time_s_[r])) return Status::InvalidArgument(Where("", r) + ", " + label + ": not finite");
      if (r > 0 && !(time_s_[r] > time_s_[r - 1])) {
        return Status::InvalidArgument(Where("", r) + ", " + label + ": " + FormatNumber((*t)[r]) +
                                       " does not increase (the line before has " + FormatNumber((*t)[r - 1]) + ")");
      }
    }
    return Status::Ok();
  }

  codec::DelimitedTable t_;
  int time_col_ = -1;
  std::string time_unit_;
  std::vector<double> time_s_;
};

class MdfSource : public Source {
 public:
  static Result<std::unique_ptr<MdfSource>> Create(std::string_view bytes, const TestRunMeta& meta) {
    auto file = mdf4::ParseMdf4(bytes);
    if (!file.ok()) return file.status();
    auto s = std::unique_ptr<MdfSource>(new MdfSource(std::move(file).value()));
    const auto mapped = meta.channels.find(std::string(kTimeKey));
    if (mapped != meta.channels.end() && !mapped->second.empty()) {
      auto found = s->file_.Find(mapped->second);
      if (!found.ok()) return Status::FieldError("/channels/time", found.status().message());
      if (found->channel != nullptr) {
        return Status::FieldError("/channels/time", "'" + mapped->second +
                                                        "' is not a time master; MDF4 channels use the time master "
                                                        "of their group");
      }
    }
    const auto unit = meta.units.find(std::string(kTimeKey));
    if (unit != meta.units.end()) {
      HEVCAL_ASSIGN_OR_RETURN(s->time_factor_, Factor(*FindKey(kTimeKey), unit->second, 1.0));
    }
    return s;
  }

  std::vector<FileChannelInfo> List() const override {
    std::vector<FileChannelInfo> out;
    for (const mdf4::ChannelGroup& g : file_.groups) {
      for (const mdf4::Channel& c : g.channels) out.push_back({c.name, c.unit});
    }
    return out;
  }

  Result<Samples> Get(const std::string& name) const override {
    HEVCAL_ASSIGN_OR_RETURN(const mdf4::File::Found found, file_.Find(name));
    const mdf4::ChannelGroup& g = *found.group;
    const std::vector<double>& t = g.time_s;
    for (size_t i = 1; i < t.size(); ++i) {
      if (!(t[i] > t[i - 1])) {
        return Status::InvalidArgument(WhereIn(g, i) + ": time master '" + g.master_name + "' does not increase (" +
                                       FormatNumber(t[i]) + " s after " + FormatNumber(t[i - 1]) + " s)");
      }
    }
    Samples s;
    if (found.channel == nullptr) {
      s.unit = "s";
      for (size_t i = 0; i < t.size(); ++i) {
        s.time_s.push_back(t[i] * time_factor_);
        s.values.push_back(t[i]);
        s.at.push_back(i);
      }
      return s;
    }
    const mdf4::Channel& c = *found.channel;
    s.unit = c.unit;
    for (size_t i = 0; i < c.values.size(); ++i) {
      if (!c.valid(i) || std::isnan(c.values[i])) continue;
      s.time_s.push_back(t[i] * time_factor_);
      s.values.push_back(c.values[i]);
      s.at.push_back(i);
    }
    return s;
  }

  std::string Where(const std::string& name, size_t at) const override {
    auto found = file_.Find(name);
    return found.ok() ? WhereIn(*found->group, at) : "record " + std::to_string(at);
  }

 private:
  explicit MdfSource(mdf4::File f) : file_(std::move(f)) {}
  static std::string WhereIn(const mdf4::ChannelGroup& g, size_t at) {
    char hex[24];
    std::snprintf(hex, sizeof hex, "0x%llx", static_cast<unsigned long long>(g.dg_offset));
    return "record " + std::to_string(at) + " of DGBLOCK at " + hex;
  }

  mdf4::File file_;
  double time_factor_ = 1.0;
};

}  // namespace

Status CheckUnitFor(std::string_view key, std::string_view unit) {
  const KeyInfo* info = FindKey(key);
  if (info == nullptr) return Status::InvalidArgument("unknown signal '" + std::string(key) + "'");
  auto f = Factor(*info, unit, 1.0);
  return f.ok() ? Status::Ok() : f.status();
}

std::map<std::string, std::string> GuessChannels(const std::vector<FileChannelInfo>& channels) {
  std::map<std::string, std::string> out;
  std::vector<std::pair<std::string, std::string>> keys;  // normalized name, without its unit suffix
  for (const FileChannelInfo& c : channels) {
    std::string name = c.name;
    const size_t backslash = name.find('\\');
    if (backslash != std::string::npos) name = name.substr(0, backslash);
    keys.emplace_back(Normalize(name), Normalize(codec::SplitUnitSuffix(name).base));
  }
  for (const KeyInfo& k : Keys()) {
    for (std::string_view alias : k.aliases) {
      for (size_t i = 0; i < channels.size() && !out.count(std::string(k.key)); ++i) {
        if (keys[i].first == alias || keys[i].second == alias) out[std::string(k.key)] = channels[i].name;
      }
      if (out.count(std::string(k.key))) break;
    }
  }
  return out;
}

Result<DecodedFile> DecodeMeasuredFile(std::string_view bytes, const TestRunMeta& meta, const DecodeOptions& options) {
  DecodedFile out;
  const bool mdf = meta.format == "mf4" || (meta.format.empty() && mdf4::LooksLikeMdf(bytes));
  out.format = mdf ? "mf4" : "csv";
  std::unique_ptr<Source> source;
  std::string csv_time_channel;
  std::string csv_time_unit;
  size_t csv_rows = 0;
  if (mdf) {
    HEVCAL_ASSIGN_OR_RETURN(source, MdfSource::Create(bytes, meta));
  } else {
    HEVCAL_ASSIGN_OR_RETURN(auto csv, CsvSource::Create(bytes, meta));
    csv_time_channel = csv->TimeColumn();
    csv_time_unit = csv->TimeUnit();
    csv_rows = csv->Rows();
    source = std::move(csv);
  }
  out.channels = source->List();
  const std::map<std::string, std::string> guesses = GuessChannels(out.channels);
  if (!mdf) out.used.push_back({std::string(kTimeKey), csv_time_channel, csv_time_unit,
                                !meta.channels.count(std::string(kTimeKey)), csv_rows});

  for (int i = 0; i < kSignalCount; ++i) {
    const Signal sig = static_cast<Signal>(i);
    const std::string key(SignalName(sig));
    const KeyInfo& info = *FindKey(key);
    std::string name;
    bool guessed = false;
    if (const auto m = meta.channels.find(key); m != meta.channels.end()) {
      name = m->second;
    } else if (const auto g = guesses.find(key); g != guesses.end()) {
      name = g->second;
      guessed = true;
    }
    if (!mdf && name == csv_time_channel) name.clear();
    if (name.empty()) {
      if (sig == Signal::kSpeed) {
        std::string names;
        for (size_t c = 0; c < out.channels.size() && c < 12; ++c) names += (c ? ", " : "") + out.channels[c].name;
        return Status::FieldError("/channels/speed",
                                  "no channel is mapped to the vehicle speed and none is named like it (channels: " +
                                      names + ")");
      }
      continue;
    }
    auto samples = source->Get(name);
    if (!samples.ok()) {
      if (samples.status().code() == StatusCode::kNotFound) {
        return Status::FieldError("/channels/" + key, samples.status().message());
      }
      return samples.status();
    }
    const std::string label = Label(name, key);
    const auto unit_override = meta.units.find(key);
    std::string unit = unit_override != meta.units.end() ? unit_override->second
                       : !samples->unit.empty()          ? samples->unit
                                                         : codec::UnitFromName(name);
    if (unit.empty()) unit = std::string(info.default_unit);
    if (unit.empty() && info.quantity) {
      return Status::InvalidArgument(label + ": no unit in the file or the name; give units." + key + " (e.g. \"" +
                                     std::string(codec::SiUnit(*info.quantity)) + "\")");
    }
    auto factor = Factor(info, unit, options.fuel_density_g_per_l);
    if (!factor.ok()) return Status::InvalidArgument(label + ": " + factor.status().message());
    if (samples->values.size() < 2) {
      return Status::InvalidArgument(label + ": " + std::to_string(samples->values.size()) +
                                     " valid samples (at least 2 are needed)");
    }
    MeasuredSeries series;
    series.time_s = std::move(samples->time_s);
    series.values.resize(samples->values.size());
    for (size_t k = 0; k < samples->values.size(); ++k) {
      const double raw = samples->values[k];
      const double si = raw * *factor;
      if (!std::isfinite(si) || si < info.min_si || si > info.max_si) {
        return Status::InvalidArgument(source->Where(name, samples->at[k]) + ", " + label + ": " + FormatNumber(raw) +
                                       (unit.empty() ? "" : " " + unit) + " is outside " +
                                       FormatNumber(info.min_si / *factor) + " to " + FormatNumber(info.max_si / *factor) +
                                       (unit.empty() ? "" : " " + unit) + " (check the unit)");
      }
      series.values[k] = si;
    }
    out.used.push_back({key, name, info.quantity ? unit : "", guessed, series.values.size()});
    out.run.series[static_cast<size_t>(i)] = std::move(series);
  }
  if (meta.initial_soc_pct) out.run.initial_soc = *meta.initial_soc_pct / 100.0;
  out.run.time_offset_s = meta.time_offset_s;
  out.run.bag_emissions_g = meta.emissions_g;
  return out;
}

}  // namespace hevcal::testcell
