// The crash loop (issue 16): concurrent writers upload versions and submit simulate jobs
// while the server is killed with SIGKILL again and again; after the last restart every
// acknowledged write is there with its content hash, every acknowledged job exists and
// finishes, no job has more than one run (a succeeded simulate exactly one) and SQLite's
// integrity check passes. Short in CI; long on demand:
//   HEVCAL_CRASH_LOOP_KILLS=100 HEVCAL_CRASH_LOOP_WRITERS=8 build/tests/api/hevcal_api_tests --gtest_filter='CrashLoop.*'
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "server/storage/database.h"
#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

int EnvInt(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? std::atoi(value) : fallback;
}

struct Acknowledged {
  std::string name;
  std::int64_t version = 0;
  std::string sha256;
};

TEST(CrashLoop, EveryAcknowledgedWriteSurvivesSigkillsAndEveryJobHasOneRun) {
  const int kills = EnvInt("HEVCAL_CRASH_LOOP_KILLS", 6);
  const int writers = EnvInt("HEVCAL_CRASH_LOOP_WRITERS", 4);
  TestServer server(TestServer::Options{{"--job-workers", "2"}, ""});
  server.Start();
  UploadDemoVehicle(server);
  UploadCycles(server);
  ASSERT_EQ(GenerateCalibration(server, "c", false), 1);

  std::mutex mutex;
  std::vector<Acknowledged> versions;  // GUARDED_BY(mutex)
  std::vector<std::int64_t> jobs;      // GUARDED_BY(mutex)
  std::atomic<long> attempts{0};
  std::atomic<long> unanswered{0};  // the connection failed: the server was being killed or restarted
  std::atomic<long> refused{0};     // answered, but not 2xx
  std::mt19937 random(12345);
  for (int kill = 0; kill < kills; ++kill) {
    std::atomic<bool> stop{false};
    std::vector<std::thread> threads;
    for (int w = 0; w < writers; ++w) {
      threads.emplace_back([&, w] {
        for (long i = 0; !stop.load(); ++i) {
          ++attempts;
          if (i % 4 == 3) {
            // A simulate job (it runs on, is interrupted, requeued: one run in the end).
            const HttpResult r = server.Post(
                "/api/v1/jobs", R"({"type":"simulate","calibration":"c","cycle":"udds","timeseries":false})",
                "application/json");
            if (r.status == 202) {
              std::lock_guard<std::mutex> lock(mutex);
              jobs.push_back(r.Json()["id"].get<std::int64_t>());
            } else {
              ++(r.status == 0 ? unanswered : refused);
              if (r.status == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // down: wait
            }
            continue;
          }
          const std::string name = "w" + std::to_string(w);
          const std::string csv = "time_s,speed_mps\n0,0\n1," + std::to_string(kill) + "." + std::to_string(i) +
                                  "\n2,0\n";
          const HttpResult r = server.Post("/api/v1/cycles/" + name, csv, "text/csv");
          if (r.status == 201 || r.status == 200) {
            const Json info = r.Json();
            std::lock_guard<std::mutex> lock(mutex);
            versions.push_back({name, info["version"].get<std::int64_t>(), info["sha256"].get<std::string>()});
          } else {
            ++(r.status == 0 ? unanswered : refused);
            if (r.status == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
            if (r.status != 0) ADD_FAILURE() << "a write was answered " << r.status << ": " << r.body;
          }
        }
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300 + random() % 1200));
    server.Kill9();
    stop = true;
    for (std::thread& t : threads) t.join();
    server.Start();
  }

  // Every acknowledged version is stored with the content that was acknowledged.
  for (const Acknowledged& a : versions) {
    const HttpResult r = server.Get("/api/v1/cycles/" + a.name + "/versions/" + std::to_string(a.version));
    ASSERT_EQ(r.status, 200) << a.name << " v" << a.version;
    EXPECT_EQ(r.Header("etag"), "\"" + a.sha256 + "\"") << a.name << " v" << a.version;
  }
  // Every acknowledged job finishes; a succeeded one has exactly one run.
  int succeeded = 0;
  int interrupted = 0;
  for (const std::int64_t id : jobs) {
    const Json job = WaitForJob(server, id, std::chrono::seconds(300));
    ASSERT_TRUE(IsFinished(job)) << job.dump();
    if (job["interruptions"].get<int>() > 0) ++interrupted;
    const std::size_t runs = server.Get("/api/v1/runs?job_id=" + std::to_string(id)).Json()["runs"].size();
    if (job["status"] == "succeeded") {
      ++succeeded;
      EXPECT_EQ(runs, 1u) << job.dump();
    } else {
      EXPECT_LE(runs, 1u) << job.dump();
    }
  }
  ASSERT_EQ(server.Stop(), 0);
  auto db = storage::Database::Open(server.db_path());
  ASSERT_TRUE(db.ok());
  EXPECT_EQ(*(*db)->QueryInt("SELECT COUNT(*) FROM (SELECT job_id FROM runs GROUP BY job_id HAVING COUNT(*) > 1)"), 0);
  auto check = (*db)->Prepare("PRAGMA integrity_check");
  ASSERT_TRUE(check.ok());
  ASSERT_TRUE(*check->Step());
  EXPECT_EQ(check->ColumnString(0), "ok");
  std::printf("crash loop: %d SIGKILLs, %d writers, %ld requests (%ld unanswered, %ld refused), %zu acknowledged "
              "versions, %zu acknowledged jobs (%d succeeded, %d interrupted at least once), 0 lost\n",
              kills, writers, attempts.load(), unanswered.load(), refused.load(), versions.size(), jobs.size(), succeeded,
              interrupted);
  EXPECT_GT(versions.size(), 0u);
  EXPECT_GT(jobs.size(), 0u);
}

}  // namespace
}  // namespace hevcal::testing
