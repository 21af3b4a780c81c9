#include "server/cli/args.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace hevcal::cli {

Result<Args> Args::Parse(const std::vector<std::string>& args,
                         std::initializer_list<std::string_view> value_flags,
                         std::initializer_list<std::string_view> switches) {
  Args parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (!arg.starts_with("--") || arg == "--") {
      parsed.positional_.push_back(arg);
      continue;
    }
    std::string flag = arg;
    std::optional<std::string> value;
    const std::size_t eq = arg.find('=');
    if (eq != std::string::npos) {
      flag = arg.substr(0, eq);
      value = arg.substr(eq + 1);
    }
    const std::string_view name = std::string_view(flag).substr(2);
    const bool takes_value = std::find(value_flags.begin(), value_flags.end(), name) != value_flags.end();
    const bool is_switch = std::find(switches.begin(), switches.end(), name) != switches.end();
    if (!takes_value && !is_switch) return Status::InvalidArgument("unknown flag " + flag);
    if (is_switch) {
      if (value) return Status::InvalidArgument(flag + " takes no value");
      parsed.values_[std::string(name)] = "true";
      continue;
    }
    if (!value) {
      if (i + 1 >= args.size()) return Status::InvalidArgument(flag + " needs a value");
      value = args[++i];
    }
    parsed.values_[std::string(name)] = *value;
  }
  return parsed;
}

std::optional<std::string> Args::Get(std::string_view flag) const {
  const auto it = values_.find(std::string(flag));
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::GetOr(std::string_view flag, std::string fallback) const {
  return Get(flag).value_or(std::move(fallback));
}

Result<std::string> Args::Require(std::string_view flag) const {
  auto value = Get(flag);
  if (!value) return Status::InvalidArgument("missing --" + std::string(flag));
  return *value;
}

Result<std::optional<long long>> Args::GetInt(std::string_view flag) const {
  const auto value = Get(flag);
  if (!value) return std::optional<long long>();
  long long number = 0;
  const auto [end, ec] = std::from_chars(value->data(), value->data() + value->size(), number);
  if (ec != std::errc() || end != value->data() + value->size()) {
    return Status::InvalidArgument("--" + std::string(flag) + ": not an integer ('" + *value + "')");
  }
  return std::optional<long long>(number);
}

Result<std::optional<double>> Args::GetDouble(std::string_view flag) const {
  const auto value = Get(flag);
  if (!value) return std::optional<double>();
  double number = 0;
  const auto [end, ec] = std::from_chars(value->data(), value->data() + value->size(), number);
  if (ec != std::errc() || end != value->data() + value->size() || !std::isfinite(number)) {
    return Status::InvalidArgument("--" + std::string(flag) + ": not a number ('" + *value + "')");
  }
  return std::optional<double>(number);
}

Result<std::vector<double>> Args::GetNumberList(std::string_view flag, std::vector<double> fallback) const {
  const auto value = Get(flag);
  if (!value) return fallback;
  std::vector<double> out;
  size_t start = 0;
  while (start <= value->size()) {
    const size_t end = std::min(value->find(',', start), value->size());
    const std::string item = value->substr(start, end - start);
    start = end + 1;
    if (item.empty()) continue;
    double v = 0;
    const auto [last, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (ec != std::errc() || last != item.data() + item.size() || !std::isfinite(v)) {
      return Status::InvalidArgument("--" + std::string(flag) + ": '" + item + "' is not a number");
    }
    out.push_back(v);
  }
  if (out.empty()) return Status::InvalidArgument("--" + std::string(flag) + ": needs at least one value");
  return out;
}

}  // namespace hevcal::cli
