#include "server/cli/run_inputs.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "server/cli/command.h"
#include "server/codec/json_parse.h"
#include "server/codec/model_json.h"

namespace hevcal::cli {

Status InFile(const std::string& path, const Status& s) {
  return Status(s.code(), path + ": " + s.message());
}

namespace {

namespace fs = std::filesystem;

Result<std::string> ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Result<codec::Json> ReadJson(const std::string& path) {
  HEVCAL_ASSIGN_OR_RETURN(std::string text, ReadText(path));
  auto j = codec::ParseJson(text);
  if (!j.ok()) return InFile(path, j.status());
  return std::move(j).value();
}

Result<DriveCycle> ReadCycleFile(const std::string& path) {
  HEVCAL_ASSIGN_OR_RETURN(std::string text, ReadText(path));
  auto c = codec::CycleFromText(text, fs::path(path).stem().string());
  if (!c.ok()) return InFile(path, c.status());
  return std::move(c).value();
}

Result<DriveCycle> NamedCycle(const std::string& name, const std::string& dir) {
  if (dir.empty()) {
    return Status::NotFound(name + ": no cycles folder (give --cycles-dir DIR or set HEVCAL_CYCLES_DIR)");
  }
  for (const char* ext : {".csv", ".json", ".txt", ".tsv"}) {
    const fs::path p = fs::path(dir) / (name + ext);
    if (fs::exists(p)) return ReadCycleFile(p.string());
  }
  return Status::NotFound(name + ": no such cycle in " + dir + " (looked for " + name + ".csv, .json, .txt, .tsv)");
}

}  // namespace

std::string DefaultCyclesDir() {
  if (const char* env = std::getenv("HEVCAL_CYCLES_DIR"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const fs::path dir = exe.parent_path().parent_path().parent_path() / "shared" / "data" / "cycles";
  return fs::is_directory(dir, ec) ? dir.lexically_normal().string() : "";
}

Result<std::string> LoadBytes(const std::string& path) { return ReadText(path); }

Result<codec::Json> LoadJson(const std::string& path) { return ReadJson(path); }

Result<std::shared_ptr<const Vehicle>> LoadVehicle(const std::string& path) {
  HEVCAL_ASSIGN_OR_RETURN(codec::Json j, ReadJson(path));
  auto v = codec::VehicleModelFromJson(j);
  if (!v.ok()) return InFile(path, v.status());
  return std::make_shared<const Vehicle>(std::move(v).value());
}

Result<codec::CalibrationDocument> LoadCalibration(const std::string& path) {
  HEVCAL_ASSIGN_OR_RETURN(codec::Json j, ReadJson(path));
  auto d = codec::CalibrationDocumentFromJson(j);
  if (!d.ok()) return InFile(path, d.status());
  if (d->calibration.name.empty()) d->calibration.name = fs::path(path).stem().string();
  return std::move(d).value();
}

Result<ReadyCycle> LoadCycle(const std::string& argument, const std::string& cycles_dir) {
  if (auto composite = BuiltInComposite(argument)) {
    auto r = ResolveComposite(*composite, [&](const std::string& name) { return NamedCycle(name, cycles_dir); });
    if (!r.ok()) return r.status();
    return CompositeReadyCycle(argument, std::move(r).value());
  }
  const fs::path p(argument);
  const std::string ext = p.extension().string();
  ReadyCycle out;
  if (ext == ".csv" || ext == ".json" || ext == ".txt" || ext == ".tsv") {
    HEVCAL_ASSIGN_OR_RETURN(out.cycle, ReadCycleFile(argument));
  } else {
    HEVCAL_ASSIGN_OR_RETURN(out.cycle, NamedCycle(argument, cycles_dir));
  }
  out.name = p.stem().string();
  return out;
}

Result<std::vector<ReadyCycle>> LoadCycles(const std::string& list, const std::string& cycles_dir) {
  std::vector<ReadyCycle> out;
  for (const std::string& item : SplitCommaList(list)) {
    HEVCAL_ASSIGN_OR_RETURN(ReadyCycle c, LoadCycle(item, cycles_dir));
    for (const ReadyCycle& seen : out) {
      if (seen.name == c.name) return Status::InvalidArgument("cycle '" + c.name + "' given twice");
    }
    out.push_back(std::move(c));
  }
  if (out.empty()) return Status::InvalidArgument("no cycle given");
  return out;
}

Status WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) return Status::Unavailable(path + ": cannot be written");
  return Status::Ok();
}

}  // namespace hevcal::cli
