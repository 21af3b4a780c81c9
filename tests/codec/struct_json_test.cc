#include "server/codec/struct_json.h"

#include <gtest/gtest.h>

#include "server/codec/json_reader.h"
#include "server/codec/model_json.h"
#include "server/codec/problem_json.h"

namespace hevcal::codec {
namespace {

struct Request {
  std::string name;
  double soc_pct = 35;
  bool flag = false;
  std::optional<std::string> note;
  std::vector<std::int64_t> ids;
};

const StructCodec<Request>& Fields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<Request>();
    c->Member("name", &Request::name, StringType("expected a name"), Required("expected a name"), "the name")
        .Member("soc_pct", &Request::soc_pct, OpenIntervalType(0, 100, "expected a number between 0 and 100"),
                Optional(), "SOC, %")
        .Member("flag", &Request::flag, BoolType(), Optional(false), "a flag")
        .Member("note", &Request::note, StringType(), "a note")
        .Member("ids", &Request::ids, ArrayType(IntegerType(1, "expected an id"), "expected a non-empty array"),
                Required("expected a non-empty array"), "ids");
    return c;
  }();
  return *codec;
}

TEST(StructCodec, ReadsDefaultsAndWritesTheCanonicalJson) {
  auto r = Fields().Read(Json::parse(R"({"name": "a", "ids": [1, 2], "note": null})"));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->name, "a");
  EXPECT_EQ(r->soc_pct, 35);
  EXPECT_FALSE(r->note);
  const Json canonical = Fields().Write(*r);
  EXPECT_EQ(canonical, Json::parse(R"({"name": "a", "soc_pct": 35, "flag": false, "ids": [1, 2]})"));
  auto again = Fields().Read(canonical);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(Fields().Write(*again), canonical);
}

TEST(StructCodec, ReportsEveryFieldErrorUnknownFieldsFirst) {
  const Status s = Fields().Read(Json::parse(R"({"zz": 1, "soc_pct": 120, "flag": null, "ids": [1, 0]})")).status();
  ASSERT_FALSE(s.ok());
  std::vector<std::string> pointers;
  for (const FieldIssue& issue : s.issues()) pointers.push_back(issue.pointer);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/zz", "/name", "/soc_pct", "/flag", "/ids/1"}));
  EXPECT_EQ(s.message(), "/zz: unknown field");
  EXPECT_EQ(s.issues()[1].reason, "expected a name");
  // The problem+json body lists them all.
  EXPECT_EQ(ProblemJson(s)["errors"].size(), 5u);
  EXPECT_EQ(ProblemJson(s)["status"], 400);
}

TEST(StructCodec, SchemaComesFromTheSameFields) {
  const Json schema = Fields().Schema();
  EXPECT_EQ(schema["required"], Json::parse(R"(["name", "ids"])"));
  EXPECT_EQ(schema["properties"]["soc_pct"]["exclusiveMaximum"], 100);
  EXPECT_EQ(schema["properties"]["note"]["description"], "a note");
  EXPECT_FALSE(schema["additionalProperties"].get<bool>());
}

TEST(ObjectReader, CollectsEveryErrorOfADocument) {
  const Status s = EngineFromJson(Json::parse(
                                      R"({"kind": "engine", "speed_rpm": [1, "x"], "torque_nm": [1],
                                          "fuel_gps": [[1]], "max_torque_nm": [1], "max_rpm": 10, "fuel_gsp": 1})"))
                       .status();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "/speed_rpm/1: expected a number, got a string");  // the first stays primary
  std::vector<std::string> pointers;
  for (const FieldIssue& issue : s.issues()) pointers.push_back(issue.pointer);
  // "/fuel": an engine map names its fuel (no E85 default).
  EXPECT_EQ(pointers, (std::vector<std::string>{"/speed_rpm/1", "/min_rpm", "/fuel", "/fuel_gsp"}));
}

}  // namespace
}  // namespace hevcal::codec
