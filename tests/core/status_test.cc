#include "core/status.h"

#include <gtest/gtest.h>

namespace hevcal {
namespace {

TEST(Status, FieldErrorCarriesItsLocationAsData) {
  const Status s = Status::FieldError("/mass_kg", "must be > 0");
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "/mass_kg: must be > 0");
  ASSERT_EQ(s.issues().size(), 1u);
  EXPECT_EQ(s.issues()[0], (FieldIssue{"/mass_kg", "must be > 0"}));
  EXPECT_EQ(s.Pointer(), "/mass_kg");
  EXPECT_EQ(s.Reason(), "must be > 0");
  // A message that merely looks like a location is not one.
  const Status text = Status::InvalidArgument("/a: b");
  EXPECT_TRUE(text.issues().empty());
  EXPECT_EQ(text.Pointer(), "");
  EXPECT_EQ(text.Reason(), "/a: b");
}

TEST(Status, PrefixedPrefixesEveryIssue) {
  const Status s = Status::FieldErrors({{"/fuel_gps/3/7", "not finite"}, {"/min_rpm", "missing"}}).Prefixed("/engine");
  EXPECT_EQ(s.message(), "/engine/fuel_gps/3/7: not finite");
  ASSERT_EQ(s.issues().size(), 2u);
  EXPECT_EQ(s.issues()[0].pointer, "/engine/fuel_gps/3/7");
  EXPECT_EQ(s.issues()[1].pointer, "/engine/min_rpm");
  // An error without issues becomes one at the prefix, with its code.
  const Status found = Status::NotFound("engine map 'x' not found").Prefixed("/engine");
  EXPECT_EQ(found.code(), StatusCode::kNotFound);
  EXPECT_EQ(found.message(), "/engine: engine map 'x' not found");
  EXPECT_EQ(found.Pointer(), "/engine");
  EXPECT_EQ(found.Reason(), "engine map 'x' not found");
  EXPECT_TRUE(Status::Ok().Prefixed("/x").ok());
}

TEST(Status, UpdateCollectsIssuesAfterTheFirstError) {
  Status s;
  s.Update(Status::Ok());
  EXPECT_TRUE(s.ok());
  s.Update(Status::FieldError("/a", "missing"));
  s.Update(Status::FieldError("/b", "unknown field"));
  EXPECT_EQ(s.message(), "/a: missing");
  ASSERT_EQ(s.issues().size(), 2u);
  EXPECT_EQ(s.issues()[1].pointer, "/b");
  // An error that names no field stays alone.
  Status internal = Status::Internal("boom");
  internal.Update(Status::FieldError("/a", "missing"));
  EXPECT_TRUE(internal.issues().empty());
  EXPECT_EQ(internal.message(), "boom");
}

TEST(Status, IssuesAreCappedAndContextKeepsThem) {
  std::vector<FieldIssue> many;
  for (int i = 0; i < 150; ++i) many.push_back({"/x/" + std::to_string(i), "bad"});
  const Status s = Status::FieldErrors(many);
  EXPECT_EQ(s.issues().size(), Status::kMaxIssues);
  const Status context = Status::FieldError("/a", "b").WithContext("seed step demo");
  EXPECT_EQ(context.message(), "seed step demo: /a: b");
  EXPECT_EQ(context.Pointer(), "/a");
}

}  // namespace
}  // namespace hevcal
