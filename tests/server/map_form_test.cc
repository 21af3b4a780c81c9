#include "server/codec/map_form.h"

#include <gtest/gtest.h>

#include "server/http/multipart.h"

namespace hevcal::codec {
namespace {

using Json = nlohmann::json;
using codec::FormPart;

FormPart File(std::string name, std::string body) { return {std::move(name), "f.csv", "text/csv", std::move(body)}; }
FormPart Field(std::string name, std::string value) { return {std::move(name), "", "", std::move(value)}; }

TEST(GridCsv, ParsesAxesAndValues) {
  auto grid = ParseGridCsv("\xef\xbb\xbfspeed_rad_s\\torque_Nm,10,20\r\n# note\n\n1,0.1,0.2\r\n2,0.3,0.4\n");
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  EXPECT_EQ(grid->row_axis, "speed_rad_s");
  EXPECT_EQ(grid->col_axis, "torque_Nm");
  EXPECT_EQ(grid->rows, (std::vector<double>{1, 2}));
  EXPECT_EQ(grid->cols, (std::vector<double>{10, 20}));
  EXPECT_EQ(grid->values, (std::vector<std::vector<double>>{{0.1, 0.2}, {0.3, 0.4}}));
}

TEST(GridCsv, ErrorsNameLineAndColumn) {
  EXPECT_EQ(ParseGridCsv("a\\b,1,2\n1,2,x\n").status().message(), "line 2, column 3: not a number ('x')");
  EXPECT_EQ(ParseGridCsv("a\\b,1,2\n1,2\n").status().message(), "line 2: expected 3 cells like the header, got 2");
  EXPECT_NE(ParseGridCsv("speed,1,2\n1,2,3\n").status().message().find("corner cell"), std::string::npos);
  EXPECT_EQ(ParseGridCsv("a\\b,1,2\n1,2,nan\n").status().message(), "line 2, column 3: not a finite number ('nan')");
  EXPECT_EQ(ParseGridCsv("a\\b,1,inf\n1,2,3\n").status().message(), "line 1, column 3: not a finite number ('inf')");
  EXPECT_EQ(ParseGridCsv("a\\b,1,2\n1e999,2,3\n").status().message(),
            "line 2, column 1: not a finite number ('1e999')");
  EXPECT_FALSE(ParseGridCsv("").ok());
  EXPECT_FALSE(ParseGridCsv("a\\b,1\n").ok());
}

TEST(MapForm, EngineFromGridAndTableWithRadPerSecondAxes) {
  const std::vector<FormPart> parts = {
      File("fuel_gps", "speed_rad_s\\torque_Nm,10,20\n104.7197551197,1,2\n209.4395102393,3,4\n"),
      File("max_torque_nm", "speed_rad_s,speed_rpm,max_torque_Nm,closed_throttle_torque_Nm\n"
                            "104.7197551197,1000,100,-5\n209.4395102393,2000,110,-6\n"),
      Field("min_rpm", "1000"), Field("fuel.name", "E10"), Field("fuel.lhv_j_per_g", "42000"),
      Field("description", "123")};
  auto map = MapJsonFromForm("engine", "e1", parts);
  ASSERT_TRUE(map.ok()) << map.status().ToString();
  EXPECT_EQ((*map)["kind"], "engine");
  EXPECT_EQ((*map)["name"], "e1");
  EXPECT_NEAR((*map)["speed_rpm"][0].get<double>(), 1000, 1e-9);
  EXPECT_EQ((*map)["torque_nm"], Json::parse("[10,20]"));
  EXPECT_EQ((*map)["fuel_gps"], Json::parse("[[1,2],[3,4]]"));
  EXPECT_EQ((*map)["max_torque_nm"], Json::parse("[100,110]"));
  EXPECT_EQ((*map)["min_rpm"], 1000);
  EXPECT_EQ((*map)["fuel"]["name"], "E10");
  EXPECT_EQ((*map)["fuel"]["lhv_j_per_g"], 42000);
  EXPECT_EQ((*map)["description"], "123");
}

// A form field that is no finite number stays text (NaN has no JSON text: the multipart
// fuzz target found the form's document did not read back as itself).
TEST(MapForm, AFieldThatIsNoFiniteNumberStaysText) {
  const std::vector<FormPart> parts = {File("fuel_gps", "speed_rpm\\torque_Nm,10,20\n1000,1,2\n2000,3,4\n"),
                                       Field("min_rpm", "nan"), Field("max_rpm", "1e999")};
  auto map = MapJsonFromForm("engine", "e1", parts);
  ASSERT_TRUE(map.ok()) << map.status().ToString();
  EXPECT_EQ((*map)["min_rpm"], "nan");
  EXPECT_EQ((*map)["max_rpm"], "1e999");
  EXPECT_EQ(Json::parse(map->dump()), *map);
}

TEST(MapForm, TablesMustShareTheAxis) {
  const std::vector<FormPart> parts = {File("fuel_gps", "speed_rpm\\torque_Nm,10,20\n1000,1,2\n2000,3,4\n"),
                                       File("max_torque_nm", "speed_rpm,max_torque_Nm\n1000,100\n2500,110\n")};
  const Status status = MapJsonFromForm("engine", "e1", parts).status();
  EXPECT_EQ(status.Pointer(), "/max_torque_nm");
  EXPECT_NE(status.message().find("differ"), std::string::npos);
}

TEST(MapForm, MotorColumnsAreChosenByFormField) {
  const std::string curves = "speed_rpm,peak_torque_Nm,peak_regen_torque_Nm\n0,300,-300\n1000,250,-250\n";
  const std::vector<FormPart> parts = {File("efficiency", "speed_rpm\\torque_Nm,-10,10\n0,0.9,0.9\n1000,0.9,0.9\n"),
                                       File("max_torque_nm", curves), File("min_torque_nm", curves),
                                       Field("columns.max_torque_nm", "peak_torque_Nm"),
                                       Field("columns.min_torque_nm", "peak_regen_torque_Nm")};
  auto map = MapJsonFromForm("motor", "m", parts);
  ASSERT_TRUE(map.ok()) << map.status().ToString();
  EXPECT_EQ((*map)["max_torque_nm"], Json::parse("[300,250]"));
  EXPECT_EQ((*map)["min_torque_nm"], Json::parse("[-300,-250]"));
  const std::vector<FormPart> ambiguous = {File("max_torque_nm", curves)};
  EXPECT_NE(MapJsonFromForm("motor", "m", ambiguous).status().message().find("columns.max_torque_nm"),
            std::string::npos);
}

TEST(MapForm, BatteryGridsPickTheTemperatureColumnAndSocBecomesPercent) {
  const std::string ocv = "soc\\temp_C,0,25\n0,9,9.5\n0.5,10,10.5\n1,11,11.5\n";
  auto map = MapJsonFromForm("battery", "b", {File("ocv_v", ocv), Field("temperature_c", "25")});
  ASSERT_TRUE(map.ok()) << map.status().ToString();
  EXPECT_EQ((*map)["soc_pct"], Json::parse("[0,50,100]"));
  EXPECT_EQ((*map)["ocv_v"], Json::parse("[9.5,10.5,11.5]"));
  EXPECT_FALSE(MapJsonFromForm("battery", "b", {File("ocv_v", ocv)}).ok());
  EXPECT_FALSE(MapJsonFromForm("battery", "b", {File("ocv_v", ocv), Field("temperature_c", "30")}).ok());
}

TEST(MapForm, RejectsUnknownTablesAndFormsWithoutFiles) {
  EXPECT_EQ(MapJsonFromForm("engine", "e", {File("bsfc", "a\\b,1\n1,1\n")}).status().Pointer(), "/bsfc");
  EXPECT_FALSE(MapJsonFromForm("engine", "e", {Field("min_rpm", "1")}).ok());
  EXPECT_FALSE(MapJsonFromForm("turbine", "t", {}).ok());
}

TEST(Multipart, SplitsParts) {
  const std::string body =
      "--XyZ\r\nContent-Disposition: form-data; name=\"fuel_gps\"; filename=\"a;b.csv\"\r\n"
      "Content-Type: text/csv\r\n\r\nx\\y,1\r\n1,2\r\n"
      "--XyZ\r\nContent-Disposition: form-data; name=\"min_rpm\"\r\n\r\n1000\r\n--XyZ--\r\n";
  auto parts = http::ParseMultipart("multipart/form-data; boundary=\"XyZ\"", body);
  ASSERT_TRUE(parts.ok()) << parts.status().ToString();
  ASSERT_EQ(parts->size(), 2u);
  EXPECT_EQ((*parts)[0].name, "fuel_gps");
  EXPECT_EQ((*parts)[0].filename, "a;b.csv");
  EXPECT_EQ((*parts)[0].content_type, "text/csv");
  EXPECT_EQ((*parts)[0].body, "x\\y,1\r\n1,2");
  EXPECT_EQ((*parts)[1].name, "min_rpm");
  EXPECT_FALSE((*parts)[1].is_file());
  EXPECT_EQ((*parts)[1].body, "1000");
  EXPECT_FALSE(http::ParseMultipart("multipart/form-data", body).ok());
  EXPECT_FALSE(http::ParseMultipart("multipart/form-data; boundary=XyZ", "--XyZ\r\nbroken").ok());
}

}  // namespace
}  // namespace hevcal::codec
