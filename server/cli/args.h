// A small command-line parser: `--flag VALUE`, `--flag=VALUE`, `--switch`, positionals.
// Unknown flags are errors ("unknown flag --x"), so typos do not pass silently.
//
// Value type; thread-compatible.
#ifndef HEVCAL_SERVER_CLI_ARGS_H_
#define HEVCAL_SERVER_CLI_ARGS_H_

#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace hevcal::cli {

class Args {
 public:
  // `value_flags` take a value ("--db"), `switches` do not ("--soc-dependent").
  static Result<Args> Parse(const std::vector<std::string>& args,
                            std::initializer_list<std::string_view> value_flags,
                            std::initializer_list<std::string_view> switches = {});

  bool Has(std::string_view flag) const { return values_.count(std::string(flag)) > 0; }
  std::optional<std::string> Get(std::string_view flag) const;
  std::string GetOr(std::string_view flag, std::string fallback) const;
  // kInvalidArgument "missing --db" when absent.
  Result<std::string> Require(std::string_view flag) const;
  // An integer flag; kInvalidArgument when not a number.
  Result<std::optional<long long>> GetInt(std::string_view flag) const;
  // A number flag; kInvalidArgument when not a finite number.
  Result<std::optional<double>> GetDouble(std::string_view flag) const;
  // A comma list of finite numbers ("--initial-soc-pct 30,35,40"; empty items skipped);
  // `fallback` when the flag is absent; kInvalidArgument naming the flag and the item
  // otherwise, or when the list is empty.
  Result<std::vector<double>> GetNumberList(std::string_view flag, std::vector<double> fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace hevcal::cli

#endif  // HEVCAL_SERVER_CLI_ARGS_H_
