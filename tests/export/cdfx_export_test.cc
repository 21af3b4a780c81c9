// The CDFX export parsed as XML (pugixml): the CDF 2.0 element structure, one VALUE per
// parameter, one MAP and 2(K-1) CURVEs per SOC layer, axes and values equal to the schedule.
#include <map>
#include <pugixml.hpp>

#include <gtest/gtest.h>

#include "tests/export/export_checks.h"
#include "tests/export/export_fixtures.h"

namespace hevcal::exports {
namespace {

using testing::DemoSchedule;
using testing::Expected;
using testing::ExpectNear;
using testing::CheckCdfx;
using testing::HandSchedule;
using testing::MakeExport;

TEST(CdfxExport, HandSchedulesParseWithTheExpectedElements) {
  for (bool soc_dependent : {false, true}) {
    const CalibrationExport c = MakeExport(HandSchedule(soc_dependent));
    auto bytes = Export(c, ExportFormat::kCdfx);
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    EXPECT_EQ(bytes->rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>", 0), 0u);
    CheckCdfx(*bytes, c);
  }
}

TEST(CdfxExport, GeneratedDemoSchedulesParseWithTheExpectedElements) {
  for (bool soc_dependent : {false, true}) {
    const CalibrationExport c = MakeExport(DemoSchedule(soc_dependent));
    auto bytes = Export(c, ExportFormat::kCdfx);
    ASSERT_TRUE(bytes.ok());
    CheckCdfx(*bytes, c);
  }
}

TEST(CdfxExport, StaysWellFormedWithNonUtf8Bytes) {
  CalibrationExport c = MakeExport(HandSchedule(false));
  c.params[0].description = "W\xe9ight \xc3\xa9 \xed\xa0\x80 \x01";  // Latin-1, UTF-8, a surrogate, a control
  auto bytes = Export(c, ExportFormat::kCdfx);
  ASSERT_TRUE(bytes.ok());
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_buffer(bytes->data(), bytes->size()));
  const pugi::xpath_node long_name = doc.select_node("//SW-INSTANCE[SHORT-NAME='weight_efficiency']/LONG-NAME");
  EXPECT_STREQ(long_name.node().child_value(), "W?ight \xc3\xa9 ???  ");
}

TEST(CdfxExport, EscapesMarkupInNamesAndComments) {
  CalibrationExport c = MakeExport(HandSchedule(false), "a&b<c>--x");
  c.source = {{"vehicle", {{"name", "v--<1>"}, {"version", 1}}}};
  auto bytes = Export(c, ExportFormat::kCdfx);
  ASSERT_TRUE(bytes.ok());
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_buffer(bytes->data(), bytes->size(), pugi::parse_default | pugi::parse_comments));
  const pugi::xml_node tree =
      doc.child("MSRSW").child("SW-SYSTEMS").child("SW-SYSTEM").child("SW-INSTANCE-SPEC").child("SW-INSTANCE-TREE");
  EXPECT_STREQ(tree.child_value("LONG-NAME"), "a&b<c>--x v3");
  EXPECT_STREQ(tree.child_value("SHORT-NAME"), "a_b_c___x");  // a legal SHORT-NAME: a letter first
}

}  // namespace
}  // namespace hevcal::exports
