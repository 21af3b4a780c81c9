// The fixture of the in-process CLI command tests: a temporary folder per test, the demo
// vehicle and the shared cycles folder, and the command's stdout/stderr captured.
#ifndef HEVCAL_TESTS_CLI_COMMAND_TEST_H_
#define HEVCAL_TESTS_CLI_COMMAND_TEST_H_

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/testing/shared_data.h"

namespace hevcal::cli {

class CommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("hevcal-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    vehicle_ = testing::SharedPath("data/json/vehicles/p3-camaro-demo.json");
    cycles_ = testing::SharedPath("data/cycles");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // `name` inside the test's folder.
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  // Writes `text` to `name` in the test's folder; returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
  // A subcommand's in-process entry point (server/cli/*_command.h).
  using Command = int (*)(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
  // Runs `command` with fresh out_ and err_.
  int Capture(Command command, const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    return command(args, out_, err_);
  }

  std::filesystem::path dir_;
  std::string vehicle_;  // ../shared/data/json/vehicles/p3-camaro-demo.json
  std::string cycles_;   // ../shared/data/cycles
  std::ostringstream out_;
  std::ostringstream err_;
};

}  // namespace hevcal::cli

#endif  // HEVCAL_TESTS_CLI_COMMAND_TEST_H_
