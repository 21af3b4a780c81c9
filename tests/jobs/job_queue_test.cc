#include "server/jobs/job_queue.h"

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "server/storage/database.h"
#include "server/storage/job_repository.h"
#include "server/storage/migrator.h"
#include "server/util/clock.h"
#include "tests/server/temp_dir.h"

namespace hevcal::jobs {
namespace {

using codec::Json;
using codec::Optional;
using codec::Required;
using codec::StructCodec;
using storage::JobStatus;

std::atomic<int> g_reads{0};          // request bodies read
std::atomic<bool> g_release{false};   // lets blocking jobs finish

struct EchoRequest : JobRequest {
  std::string text;
  bool block = false;
  bool fail = false;
};
struct EchoInputs : JobInputs {
  std::string text;
};
struct EchoResult {
  std::string text;
};

codec::ValueType<std::string> CountedText() {
  codec::ValueType<std::string> type = codec::StringType();
  auto read = type.read;
  type.read = [read](const Json& v, const std::string& p, std::string& out) {
    ++g_reads;
    return read(v, p, out);
  };
  return type;
}

class EchoRunner final : public TypedJobRunner<EchoRequest, EchoInputs, EchoResult> {
 public:
  std::string_view type() const override { return "echo"; }
  std::string_view summary() const override { return "echoes its text"; }

 protected:
  const StructCodec<EchoRequest>& RequestCodec() const override {
    static const auto* c = [] {
      auto* codec = new StructCodec<EchoRequest>();
      codec->Member("text", &EchoRequest::text, CountedText(), Required(), "the text")
          .Member("block", &EchoRequest::block, codec::BoolType(), Optional(), "wait for the test")
          .Member("fail", &EchoRequest::fail, codec::BoolType(), Optional(), "fail");
      return codec;
    }();
    return *c;
  }
  const StructCodec<EchoInputs>& InputsCodec() const override {
    static const auto* c = [] {
      auto* codec = new StructCodec<EchoInputs>();
      codec->Member("text", &EchoInputs::text, codec::StringType(), Required(), "the text");
      return codec;
    }();
    return *c;
  }
  const StructCodec<EchoResult>& ResultCodec() const override {
    static const auto* c = [] {
      auto* codec = new StructCodec<EchoResult>();
      codec->Member("text", &EchoResult::text, codec::StringType(), Required(), "the text");
      return codec;
    }();
    return *c;
  }
  Result<EchoInputs> PrepareTyped(service::Catalog&, storage::Database&, const EchoRequest& request) const override {
    if (request.text == "unresolvable") return Status::FieldError("/text", "names nothing stored");
    EchoInputs inputs;
    inputs.text = request.text;
    return inputs;
  }
  Result<EchoResult> RunTyped(const JobContext& context, const EchoRequest& request,
                              const EchoInputs& inputs) const override {
    while (request.block && !g_release.load()) {
      if (context.cancelled()) return Status::Cancelled("cancelled");
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (request.fail) return Status::FieldError("/text", "refused");
    context.ReportProgress(0.5);
    return EchoResult{inputs.text + "!"};
  }
};

std::vector<std::unique_ptr<JobRunner>> Runners() {
  std::vector<std::unique_ptr<JobRunner>> runners;
  runners.push_back(std::make_unique<EchoRunner>());
  return runners;
}

class JobQueueTest : public ::testing::Test {
 protected:
  void SetUp() override {
    g_reads = 0;
    g_release = false;
    options_.db_path = dir_.File("jobs.db");
    options_.db_options.clock = &clock_;
    options_.catalog = &catalog_;
    options_.workers = 1;
    options_.progress_interval = std::chrono::milliseconds(10);
    auto db = storage::Database::Open(options_.db_path, options_.db_options);
    ASSERT_TRUE(db.ok());
    db_ = std::move(db).value();
    ASSERT_TRUE(storage::Migrate(*db_).ok());
  }

  std::unique_ptr<JobQueue> Start() {
    auto queue = JobQueue::Start(options_, Runners());
    EXPECT_TRUE(queue.ok()) << queue.status().ToString();
    return std::move(queue).value();
  }

  storage::JobRecord WaitFor(std::int64_t id, JobStatus status) {
    for (int i = 0; i < 2000; ++i) {
      auto job = storage::GetJob(*db_, id);
      if (job.ok() && job->status == status) return *job;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ADD_FAILURE() << "job " << id << " never became " << storage::JobStatusName(status);
    return {};
  }

  testing::TempDir dir_;
  util::FakeClock clock_;
  service::Catalog catalog_;
  JobQueueOptions options_;
  std::unique_ptr<storage::Database> db_;
};

TEST_F(JobQueueTest, RunsTheTypedRequestItReadOnceAndStoresTheCanonicalOne) {
  auto queue = Start();
  auto submitted = queue->Submit(*db_, Json::parse(R"({"type": "echo", "text": "hi"})"), "tester");
  ASSERT_TRUE(submitted.ok()) << submitted.status().ToString();
  EXPECT_EQ(submitted->status, JobStatus::kQueued);
  const storage::JobRecord job = WaitFor(submitted->id, JobStatus::kSucceeded);
  EXPECT_EQ(Json::parse(job.result), Json::parse(R"({"text": "hi!"})"));
  EXPECT_EQ(Json::parse(job.request), Json::parse(R"({"type": "echo", "text": "hi", "block": false, "fail": false})"));
  EXPECT_EQ(Json::parse(job.inputs), Json::parse(R"({"text": "hi"})"));
  EXPECT_EQ(job.created_at, "2026-01-01T00:00:00.000Z");  // the fake clock's
  EXPECT_EQ(job.progress, 1.0);
  EXPECT_EQ(g_reads.load(), 1);  // the worker reused the request read at submit
}

TEST_F(JobQueueTest, RefusesBadRequestsWithEveryErrorAndStoresNothing) {
  auto queue = Start();
  const Status unknown = queue->Submit(*db_, Json::parse(R"({"type": "bake"})"), "t").status();
  EXPECT_EQ(unknown.message(), "/type: must be one of echo");
  const Status bad = queue->Submit(*db_, Json::parse(R"({"type": "echo", "x": 1, "block": 3})"), "t").status();
  ASSERT_EQ(bad.issues().size(), 3u);
  EXPECT_EQ(bad.issues()[0].pointer, "/x");
  EXPECT_EQ(bad.issues()[1].pointer, "/text");
  EXPECT_EQ(bad.issues()[2].pointer, "/block");
  EXPECT_EQ(queue->Submit(*db_, Json::parse(R"({"type": "echo", "text": "unresolvable"})"), "t").status().Pointer(),
            "/text");
  storage::JobFilter filter;
  EXPECT_TRUE(storage::ListJobs(*db_, filter)->empty());
}

TEST_F(JobQueueTest, FailedJobsKeepTheirProblemAndCancelStopsQueuedAndRunningJobs) {
  auto queue = Start();
  const auto failing = queue->Submit(*db_, Json::parse(R"({"type": "echo", "text": "a", "fail": true})"), "t");
  const storage::JobRecord failed = WaitFor(failing->id, JobStatus::kFailed);
  const Json problem = Json::parse(failed.error);
  EXPECT_EQ(problem["status"], 400);
  EXPECT_EQ(problem["errors"][0]["pointer"], "/text");

  const auto running = queue->Submit(*db_, Json::parse(R"({"type": "echo", "text": "a", "block": true})"), "t");
  WaitFor(running->id, JobStatus::kRunning);
  const auto waiting = queue->Submit(*db_, Json::parse(R"({"type": "echo", "text": "b"})"), "t");
  auto cancelled = queue->Cancel(*db_, waiting->id);
  ASSERT_TRUE(cancelled.ok());
  EXPECT_EQ(cancelled->status, JobStatus::kCancelled);
  EXPECT_FALSE(cancelled->cancel_requested);
  auto stopping = queue->Cancel(*db_, running->id);
  ASSERT_TRUE(stopping.ok());
  EXPECT_TRUE(stopping->cancel_requested);
  WaitFor(running->id, JobStatus::kCancelled);
  // A finished job is left as it is.
  auto again = queue->Cancel(*db_, failing->id);
  EXPECT_FALSE(again->changed);
  EXPECT_EQ(again->status, JobStatus::kFailed);
}

TEST_F(JobQueueTest, ShutdownRequeuesARunningJobAndTheNextStartRunsItFromTheStoredRequest) {
  std::int64_t id = 0;
  {
    auto queue = Start();
    id = queue->Submit(*db_, Json::parse(R"({"type": "echo", "text": "later", "block": true})"), "t")->id;
    WaitFor(id, JobStatus::kRunning);
    queue->Shutdown();
  }
  EXPECT_EQ(storage::GetJob(*db_, id)->status, JobStatus::kQueued);
  g_release = true;
  auto queue = Start();
  const storage::JobRecord job = WaitFor(id, JobStatus::kSucceeded);
  EXPECT_EQ(Json::parse(job.result)["text"], "later!");
  EXPECT_EQ(job.attempts, 2);
  EXPECT_EQ(g_reads.load(), 2);  // read again from the stored canonical request
}

TEST_F(JobQueueTest, AJobACrashCutShortRunsAgainAndASecondCrashFailsIt) {
  // Left running by a crash (claimed, never finished): the next start runs it again.
  auto first = storage::InsertJob(*db_, "echo", R"({"type":"echo","text":"x"})", R"({"text":"x"})", "t");
  ASSERT_TRUE(first.ok());
  ASSERT_TRUE(storage::ClaimJob(*db_, *first).ok());
  // Another one crashes twice: claimed, recovered (interrupted), claimed again.
  auto second = storage::InsertJob(*db_, "echo", R"({"type":"echo","text":"y"})", R"({"text":"y"})", "t");
  ASSERT_TRUE(storage::ClaimJob(*db_, *second).ok());
  ASSERT_TRUE(storage::RecoverJobs(*db_, options_.max_interruptions).ok());
  ASSERT_TRUE(storage::ClaimJob(*db_, *first).ok());
  ASSERT_TRUE(storage::ClaimJob(*db_, *second).ok());
  // first: one interruption so far (the recovery above counted the first crash of both)
  auto queue = Start();
  const storage::JobRecord failed = WaitFor(*second, JobStatus::kFailed);
  EXPECT_EQ(failed.interruptions, 2);
  EXPECT_EQ(Json::parse(failed.error)["type"], "urn:hevcal:problem:interrupted");
  const storage::JobRecord also_failed = WaitFor(*first, JobStatus::kFailed);
  EXPECT_EQ(also_failed.interruptions, 2);

  auto third = storage::InsertJob(*db_, "echo", R"({"type":"echo","text":"z"})", R"({"text":"z"})", "t");
  ASSERT_TRUE(storage::ClaimJob(*db_, *third).ok());
  queue->Shutdown();
  auto restarted = Start();
  const storage::JobRecord ran = WaitFor(*third, JobStatus::kSucceeded);
  EXPECT_EQ(ran.interruptions, 1);
  EXPECT_EQ(ran.attempts, 2);
  EXPECT_EQ(Json::parse(ran.result)["text"], "z!");
}

}  // namespace
}  // namespace hevcal::jobs
