// hevcal import DIR --db PATH: loads a folder laid out like ../shared/data:
//   json/maps/*.json               maps in contract JSON ("kind" names the kind)
//   maps/{engine,motor,battery}/<name>/*.csv
//                                  grid CSVs (server/codec/map_form.h) named as in
//                                  ../shared/data (fuel_rate_g_per_s.csv, efficiency.csv,
//                                  max_torque.csv, open_circuit_voltage_V.csv, ...), scalars
//                                  from properties.csv and an optional fields.json whose
//                                  members are merged into the map
//   json/vehicles/*.json           vehicles (maps inline or by reference)
//   cycles/*.csv, cycles/*.tsv, cycles/*.txt, cycles/*.json
//                                  drive cycles named after the file
// Each document is stored on its own through the service layer (server/service/catalog.h),
// like an HTTP upload (the same content again is a no-op). A CSV map folder
// whose data lack required fields (ADVISOR files carry no operating limits) and a CSV in
// cycles/ without a time column are skipped with a note; any other invalid file is
// reported as "FILE: /field: reason" and makes the exit status 2.
// Every stored map records where it came from (map_sources: "contract JSON json/maps/x.json"
// or "raw grid CSVs maps/engine/x", and the folder), and the output says which each line is.
// A CSV map folder whose tables and axes equal a contract JSON map's (json/maps is read
// first) is skipped with a note naming that map: ../shared/data holds the ADVISOR grids
// both raw and as the contract JSON the demo vehicle uses, and one component stored under
// two names with different limits is what issue 17 found confusing.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/codec/csv.h"
#include "server/codec/json_parse.h"
#include "server/codec/map_form.h"
#include "server/service/catalog.h"

namespace hevcal::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

Result<std::string> ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound("cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Result<Json> ReadJsonFile(const fs::path& path) {
  HEVCAL_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
  return codec::ParseJson(text);
}

std::vector<fs::path> SortedEntries(const fs::path& dir, bool directories, std::string_view extension = "") {
  std::vector<fs::path> entries;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return entries;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (directories ? !entry.is_directory() : !entry.is_regular_file()) continue;
    if (!extension.empty() && entry.path().extension() != extension) continue;
    entries.push_back(entry.path());
  }
  std::sort(entries.begin(), entries.end());
  return entries;
}

// The form parts of a CSV map folder, by the file names ../shared/data uses.
struct CsvTable {
  std::string_view file;
  std::string_view field;
};
constexpr CsvTable kCsvTables[] = {
    {"engine/fuel_rate_g_per_s.csv", "fuel_gps"},
    {"engine/max_torque.csv", "max_torque_nm"},
    {"motor/efficiency.csv", "efficiency"},
    {"motor/max_torque.csv", "max_torque_nm"},
    {"motor/max_torque.csv", "min_torque_nm"},
    {"battery/open_circuit_voltage_V.csv", "ocv_v"},
    {"battery/discharge_resistance_ohm.csv", "r_discharge_ohm"},
    {"battery/charge_resistance_ohm.csv", "r_charge_ohm"},
};

// Carbon mass fraction of common fuels, for properties.csv files that name only the fuel.
double CarbonMassFraction(std::string_view fuel) {
  if (fuel == "gasoline") return 0.866;
  if (fuel == "diesel") return 0.87;
  if (fuel == "E85") return 0.57;
  return 0;
}

// Scalar fields from properties.csv (name,value,unit,note).
Status AddProperties(const fs::path& dir, std::string_view kind, std::vector<codec::FormPart>* parts) {
  auto text = ReadFile(dir / "properties.csv");
  if (!text.ok()) return Status::Ok();
  std::map<std::string, std::string> properties;
  for (const codec::TextLine& line : codec::AllLines(*text)) {
    const std::vector<std::string> fields = codec::SplitCsvLine(line.text);
    if (fields.size() < 2) continue;
    properties[fields[0]] = fields[1];
  }
  auto add = [parts](std::string name, std::string value) { parts->push_back({std::move(name), "", "", std::move(value)}); };
  if (properties.count("description")) add("description", properties["description"]);
  if (kind == "engine" && properties.count("fuel_lhv") && properties.count("fuel_density")) {
    const std::string fuel = properties.count("fuel") ? properties["fuel"] : "fuel";
    add("fuel.name", fuel);
    add("fuel.lhv_j_per_g", properties["fuel_lhv"]);
    add("fuel.density_g_per_l", properties["fuel_density"]);
    if (const double carbon = CarbonMassFraction(fuel); carbon > 0) {
      std::ostringstream value;
      value << carbon;
      add("fuel.carbon_mass_fraction", value.str());
    }
  }
  return Status::Ok();
}

void MergeInto(Json& target, const Json& patch) {
  for (const auto& [key, value] : patch.items()) {
    if (value.is_object() && target.contains(key) && target[key].is_object()) {
      MergeInto(target[key], value);
    } else {
      target[key] = value;
    }
  }
}

Result<Json> CsvMapJson(const fs::path& dir, std::string_view kind) {
  std::vector<codec::FormPart> parts;
  for (const CsvTable& table : kCsvTables) {
    const std::string_view file = table.file;
    if (!file.starts_with(kind) || file[kind.size()] != '/') continue;
    const fs::path path = dir / std::string(file.substr(kind.size() + 1));
    auto text = ReadFile(path);
    if (!text.ok()) continue;
    parts.push_back({std::string(table.field), path.filename().string(), "text/csv", std::move(*text)});
  }
  if (kind == "motor") {
    parts.push_back({"columns.max_torque_nm", "", "", "peak_torque_Nm"});
    parts.push_back({"columns.min_torque_nm", "", "", "peak_regen_torque_Nm"});
  }
  if (kind == "battery") parts.push_back({"temperature_c", "", "", "25"});
  HEVCAL_RETURN_IF_ERROR(AddProperties(dir, kind, &parts));
  HEVCAL_ASSIGN_OR_RETURN(Json map, codec::MapJsonFromForm(kind, dir.filename().string(), parts));
  if (kind == "engine" && map.contains("speed_rpm") && !map["speed_rpm"].empty()) {
    if (!map.contains("min_rpm")) map["min_rpm"] = map["speed_rpm"].front();
    if (!map.contains("max_rpm")) map["max_rpm"] = map["speed_rpm"].back();
  }
  if (fs::exists(dir / "fields.json")) {
    HEVCAL_ASSIGN_OR_RETURN(const Json fields, ReadJsonFile(dir / "fields.json"));
    if (!fields.is_object()) return Status::InvalidArgument("fields.json: expected an object");
    MergeInto(map, fields);
  }
  return map;
}

// Whether every table and axis (the array fields) of a map read from grid CSVs equals the
// same field of a contract JSON map, to 1e-6 relative (the contract JSON rounds to six
// decimals). Scalars (idle/min/max speed, fuel) may differ: they are what the JSON adds.
bool SameNumbers(const Json& a, const Json& b) {
  if (a.is_array()) {
    if (!b.is_array() || a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!SameNumbers(a[i], b[i])) return false;
    }
    return true;
  }
  if (!a.is_number() || !b.is_number()) return a == b;
  const double x = a.get<double>();
  const double y = b.get<double>();
  return std::abs(x - y) <= 1e-6 * std::max({1.0, std::abs(x), std::abs(y)});
}
bool SameGrid(const Json& csv_map, const Json& json_map) {
  if (!json_map.is_object()) return false;
  bool any = false;
  for (const auto& [key, value] : csv_map.items()) {
    if (!value.is_array()) continue;
    if (!json_map.contains(key) || !SameNumbers(value, json_map[key])) return false;
    any = true;
  }
  return any;
}

// Walks an import folder, storing each document and counting the outcomes.
// Thread-compatible.
class Importer {
 public:
  explicit Importer(storage::Database& db) : db_(db) {}

  // Whether a status says that the data lack a required field (first issue "missing").
  static bool LacksAField(const Status& status) {
    return !status.issues().empty() && status.issues().front().reason == "missing";
  }

  // `origin`, when given, says what the file is ("contract JSON", "raw grid CSVs").
  void Done(const fs::path& path, const Result<storage::PutOutcome>& outcome, std::string_view what,
            std::string_view origin = "") {
    if (!outcome.ok()) {
      ReportError(outcome.status(), path.string());
      ++failed_;
      return;
    }
    std::cout << (outcome->created ? "stored  " : "same    ") << what << " " << outcome->info.name << " v"
              << outcome->info.version << "  (" << origin << (origin.empty() ? "" : " ") << path.string() << ")\n";
    ++stored_;
  }

  // The map_sources sentence of a file below the import folder.
  static std::string Source(const fs::path& dir, const fs::path& path, std::string_view origin,
                            std::string_view note = "") {
    return std::string(origin) + " " + path.lexically_relative(dir).generic_string() + ", hevcal import " +
           dir.generic_string() + std::string(note);
  }

  void Skip(const fs::path& path, const Status& why) {
    std::cerr << "skipped " << path.string() << ": " << why.message() << "\n";
    ++skipped_;
  }

  void Run(const fs::path& dir) {
    for (const fs::path& path : SortedEntries(dir / "json" / "maps", false, ".json")) {
      auto body = ReadJsonFile(path);
      if (!body.ok()) {
        Done(path, body.status(), "map");
        continue;
      }
      const std::string kind = body->is_object() ? body->value("kind", "") : "";
      auto stored = catalog_.StoreMap(db_, kind, "", *body, "import", Source(dir, path, "contract JSON"));
      if (stored.ok()) json_maps_.push_back({kind, path, *body, stored->info.name});
      Done(path, stored, kind.empty() ? "map" : kind, "contract JSON");
    }
    for (const std::string_view kind : {"engine", "motor", "battery"}) {
      for (const fs::path& map_dir : SortedEntries(dir / "maps" / std::string(kind), true)) {
        auto map = CsvMapJson(map_dir, kind);
        if (!map.ok()) {
          Done(map_dir, map.status(), kind);
          continue;
        }
        // The same grid as a contract JSON map is not stored again under the folder's name:
        // the JSON is that grid with the operating limits it was chosen with, and a second
        // map of it (limits from the speed axis) is one an engineer would pick by mistake.
        const auto same = std::find_if(json_maps_.begin(), json_maps_.end(), [&](const JsonMap& json_map) {
          return json_map.kind == kind && SameGrid(*map, json_map.body);
        });
        if (same != json_maps_.end()) {
          Skip(map_dir, Status::InvalidArgument("raw grid CSVs with the same grid as the contract JSON " +
                                                same->path.lexically_relative(dir).generic_string() + " (stored as " +
                                                std::string(kind) + " " + same->name + ", which adds the operating limits)"));
          continue;
        }
        const bool limits_from_axis = kind == "engine" && !fs::exists(map_dir / "fields.json");
        auto stored = catalog_.StoreMap(
            db_, kind, "", *map, "import",
            Source(dir, map_dir, "raw grid CSVs",
                   limits_from_axis ? " (min_rpm and max_rpm from the grid's speed axis: not in the data)" : ""));
        if (!stored.ok() && LacksAField(stored.status())) {
          Skip(map_dir, stored.status().WithContext("the CSV data lack a required field; add it in fields.json"));
          continue;
        }
        Done(map_dir, stored, kind, "raw grid CSVs");
      }
    }
    for (const fs::path& path : SortedEntries(dir / "json" / "vehicles", false, ".json")) {
      auto body = ReadJsonFile(path);
      Done(path, body.ok() ? catalog_.StoreVehicle(db_, "", *body, "import") : Result<storage::PutOutcome>(body.status()),
           "vehicle");
    }
    for (const fs::path& path : SortedEntries(dir / "cycles", false)) {
      const std::string extension = path.extension().string();
      if (extension != ".csv" && extension != ".tsv" && extension != ".txt" && extension != ".json") continue;
      auto text = ReadFile(path);
      if (!text.ok()) {
        Done(path, text.status(), "cycle");
        continue;
      }
      const std::string head = text->substr(0, text->find('\n'));
      if ((extension == ".csv" || extension == ".tsv") && head.find("time") == std::string::npos) {
        Skip(path, Status::InvalidArgument("not a drive cycle (no time_s column)"));
        continue;
      }
      Done(path, catalog_.StoreCycleText(db_, path.stem().string(), *text, "import"), "cycle");
    }
  }

  int stored() const { return stored_; }
  int failed() const { return failed_; }
  int skipped() const { return skipped_; }

 private:
  struct JsonMap {
    std::string kind;
    fs::path path;
    Json body;
    std::string name;  // as stored
  };

  storage::Database& db_;
  service::Catalog catalog_;
  std::vector<JsonMap> json_maps_;  // the contract JSON maps stored so far
  int stored_ = 0;
  int failed_ = 0;
  int skipped_ = 0;
};

}  // namespace

int RunImport(const std::vector<std::string>& argv) {
  auto args = Args::Parse(argv, {"db"});
  if (!args.ok()) return ReportError(args.status(), "hevcal import");
  auto path = args->Require("db");
  if (!path.ok()) return ReportError(path.status(), "hevcal import");
  if (args->positional().size() != 1) {
    return ReportError(Status::InvalidArgument("expected one folder: hevcal import DIR --db PATH"), "hevcal import");
  }
  const fs::path dir = args->positional()[0];
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return ReportError(Status::NotFound("not a folder"), dir.string());
  auto db = OpenMigratedDatabase(*path);
  if (!db.ok()) return ReportError(db.status(), *path);
  Importer importer(**db);
  importer.Run(dir);
  std::cout << "imported " << importer.stored() << ", skipped " << importer.skipped() << ", failed "
            << importer.failed() << std::endl;
  return importer.failed() > 0 ? kExitBadInput : kExitOk;
}

}  // namespace hevcal::cli
