// A stored version is decoded once per process: GETs of a stored version (plain and
// resolved), job submits and the jobs' runs decode no stored document twice. The server's
// counters (hevcal_documents_decoded_total{kind} on /metrics) say how often each kind was.
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"

namespace hevcal::testing {
namespace {

std::map<std::string, int> Decodes(const TestServer& server) {
  std::map<std::string, int> counts;
  std::istringstream text(server.Get("/metrics").body);
  std::string line;
  const std::string prefix = "hevcal_documents_decoded_total{kind=\"";
  while (std::getline(text, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    const std::size_t quote = line.find('"', prefix.size());
    counts[line.substr(prefix.size(), quote - prefix.size())] = std::stoi(line.substr(line.find(' ') + 1));
  }
  return counts;
}

TEST(DecodeOnce, GetsSubmitsAndRunsDecodeNoStoredDocumentTwice) {
  TestServer server(TestServer::Options{{"--job-workers", "1"}, ""});
  server.Start();
  UploadDemoVehicle(server);
  UploadCycles(server);
  const std::map<std::string, int> after_uploads = Decodes(server);
  ASSERT_EQ(after_uploads.count("vehicle"), 1u);

  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(server.Get("/api/v1/vehicles/p3-camaro-demo/versions/1").status, 200);
    ASSERT_EQ(server.Get("/api/v1/vehicles/p3-camaro-demo/versions/1?resolve=true").status, 200);
    ASSERT_EQ(server.Get("/api/v1/maps/engine/" + server.Get("/api/v1/maps/engine").Json()["maps"][0]["name"].get<std::string>() +
                         "/versions/1").status,
              200);
  }
  std::map<std::string, int> now = Decodes(server);
  EXPECT_EQ(now["vehicle"], after_uploads.at("vehicle") + 1) << "the vehicle is decoded once, for the resolved GET";

  ASSERT_EQ(GenerateCalibration(server, "cal", false), 1);
  for (int i = 0; i < 3; ++i) {
    const std::int64_t id = SubmitJob(server, {{"type", "simulate"},
                                               {"calibration", "cal"},
                                               {"cycle", "eec2"},
                                               {"initial_soc_pct", 30 + i},
                                               {"timeseries", false}});
    ASSERT_EQ(WaitForJob(server, id)["status"], "succeeded");
  }
  const std::int64_t sweep = SubmitJob(server, {{"type", "sweep"},
                                                {"calibrations", {"cal"}},
                                                {"cycles", {"eec2", "udds"}},
                                                {"initial_soc_pct", {30, 40}}});
  ASSERT_EQ(WaitForJob(server, sweep)["status"], "succeeded");
  now = Decodes(server);
  // One vehicle, its three maps, one calibration, three cycles: each decoded at most once.
  EXPECT_EQ(now["vehicle"], after_uploads.at("vehicle") + 1);
  EXPECT_EQ(now["calibration"], after_uploads.at("calibration") + 1);
  EXPECT_EQ(now["cycle"], after_uploads.at("cycle") + 3);
  for (const char* map : {"engine", "motor", "battery"}) {
    EXPECT_LE(now[map], after_uploads.at(map) + 1) << map;
  }
}

}  // namespace
}  // namespace hevcal::testing
