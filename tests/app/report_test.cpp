// The run report's JSON (docs/CONTRACT.md): every contract field present with its JSON type, values
// carried through; the percentile behind frame_ms.
#include "crumple/app/report.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace crumple::app {
namespace {

using nlohmann::json;

class Report : public ::testing::Test {
 protected:
  Report() {
    report.frames = 240;
    report.simSeconds = 4.0;  // whole numbers must still come out as JSON floats
    report.fps = 812.5;
    report.frameP50 = 1.25;
    report.frameP99 = 3.5;
    report.scenario = "headon";
    report.seed = 7;
    report.deformEnabled = true;
    report.deformMode = "smooth";
    report.warpPath = "indexed";
    report.deformImpacts = 8;
    report.verticesMoved = 1792;
    report.deformCpuMs = 0.35;
    report.uploadBytes = 43008;
    report.deformFrameMs = {0.25, 0.75, 1.5};
    report.deformFrameCpuMs = {0.5, 1.25, 3.0};
    report.lagFramesMax = 2;
    report.lod.vertices = {77608, 19000, 4000};
    report.lod.frames = {100, 0, 20};
    CarReport red;
    red.name = "red";
    red.vertices = 59987;
    red.impacts = 4;
    red.maxDisplacement = 0.0875;
    red.dentCentroid = {0.23, -0.01, 2.08};
    red.world = {-0.8, 0.73, -2.15};
    red.lap = 0;
    red.position = 1;
    CarReport blue = red;
    blue.name = "blue";
    blue.position = 2;
    blue.maxDisplacement = 0.0;  // an undented car: 0, still a float
    report.cars = {red, blue};
    report.stateHash = "0123456789abcdef";
  }

  json parsed() const { return json::parse(toJson(report)); }

  RunReport report;
};

TEST_F(Report, HasEveryContractFieldWithItsType) {
  const json j = parsed();
  EXPECT_TRUE(j.at("frames").is_number_integer());
  EXPECT_TRUE(j.at("sim_seconds").is_number_float());
  EXPECT_TRUE(j.at("fps").is_number_float());
  EXPECT_TRUE(j.at("frame_ms").is_object());
  EXPECT_TRUE(j.at("frame_ms").at("p50").is_number_float());
  EXPECT_TRUE(j.at("frame_ms").at("p99").is_number_float());
  const json& deform = j.at("deform");
  EXPECT_TRUE(deform.at("enabled").is_boolean());
  EXPECT_TRUE(deform.at("mode").is_string());
  EXPECT_TRUE(deform.at("impacts").is_number_integer());
  EXPECT_TRUE(deform.at("vertices_moved").is_number_integer());
  EXPECT_TRUE(deform.at("cpu_ms").is_number_float());
  EXPECT_TRUE(deform.at("upload_bytes").is_number_integer());
  for (const char* key : {"frame_ms", "frame_cpu_ms"})
    for (const char* p : {"p50", "p99", "max"}) EXPECT_TRUE(deform.at(key).at(p).is_number_float()) << key << "." << p;
  EXPECT_TRUE(deform.at("lag_frames_max").is_number_integer());
  const json& lod = j.at("lod");
  EXPECT_TRUE(lod.at("levels").is_number_integer());
  for (const char* key : {"vertices", "frames"}) {
    ASSERT_TRUE(lod.at(key).is_array()) << key;
    for (const json& v : lod.at(key)) EXPECT_TRUE(v.is_number_integer()) << key;
  }
  ASSERT_TRUE(j.at("cars").is_array());
  ASSERT_EQ(j.at("cars").size(), 2u);
  for (const json& car : j.at("cars")) {
    EXPECT_TRUE(car.at("name").is_string());
    EXPECT_TRUE(car.at("vertices").is_number_integer());
    EXPECT_TRUE(car.at("impacts").is_number_integer());
    EXPECT_TRUE(car.at("max_displacement").is_number_float());
    for (const char* key : {"dent_centroid", "world"}) {
      ASSERT_TRUE(car.at(key).is_array()) << key;
      ASSERT_EQ(car.at(key).size(), 3u) << key;
      for (const json& v : car.at(key)) EXPECT_TRUE(v.is_number_float()) << key;
    }
    EXPECT_TRUE(car.at("lap").is_number_integer());
    EXPECT_TRUE(car.at("position").is_number_integer());
  }
  EXPECT_TRUE(j.at("state_hash").is_string());
}

TEST_F(Report, CarriesTheValues) {
  const json j = parsed();
  EXPECT_EQ(j["frames"], 240);
  EXPECT_DOUBLE_EQ(j["sim_seconds"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["fps"].get<double>(), 812.5);
  EXPECT_DOUBLE_EQ(j["frame_ms"]["p50"].get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(j["frame_ms"]["p99"].get<double>(), 3.5);
  EXPECT_EQ(j["deform"]["enabled"], true);
  EXPECT_EQ(j["deform"]["mode"], "smooth");
  EXPECT_EQ(j["deform"]["impacts"], 8);
  EXPECT_EQ(j["deform"]["vertices_moved"], 1792);
  EXPECT_EQ(j["deform"]["upload_bytes"], 43008);
  EXPECT_DOUBLE_EQ(j["deform"]["frame_ms"]["p99"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(j["deform"]["frame_ms"]["max"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["deform"]["frame_cpu_ms"]["p50"].get<double>(), 0.5);
  EXPECT_EQ(j["deform"]["lag_frames_max"], 2);
  EXPECT_EQ(j["lod"]["levels"], 3);
  EXPECT_EQ(j["lod"]["vertices"][1], 19000);
  EXPECT_EQ(j["lod"]["frames"][2], 20);
  EXPECT_EQ(j["cars"][0]["name"], "red");
  EXPECT_EQ(j["cars"][1]["name"], "blue");
  EXPECT_EQ(j["cars"][1]["position"], 2);
  EXPECT_DOUBLE_EQ(j["cars"][0]["max_displacement"].get<double>(), 0.0875);
  EXPECT_DOUBLE_EQ(j["cars"][0]["dent_centroid"][2].get<double>(), 2.08);
  EXPECT_DOUBLE_EQ(j["cars"][0]["world"][0].get<double>(), -0.8);
  EXPECT_EQ(j["state_hash"], "0123456789abcdef");
}

TEST_F(Report, NoCarsIsAnEmptyArray) {
  report.cars.clear();
  const json j = parsed();
  ASSERT_TRUE(j.at("cars").is_array());
  EXPECT_TRUE(j.at("cars").empty());
}

TEST_F(Report, WritesTheFileOrThrowsNamingThePath) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "crumple_report_test.json";
  writeReport(report, path.string());
  std::ifstream in(path);
  EXPECT_EQ(json::parse(in)["frames"], 240);
  std::filesystem::remove(path);

  const std::string bad = "/nonexistent-crumple-dir/r.json";
  try {
    writeReport(report, bad);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST(SpreadOf, MedianP99AndLargest) {
  std::vector<double> frames(200, 0.5);
  frames[7] = 9.0;  // one slow frame in 200: max, not p99
  frames[8] = 2.0;
  frames[9] = 2.0;
  const FrameSpread s = spreadOf(frames);
  EXPECT_EQ(s.p50, 0.5);
  EXPECT_EQ(s.p99, 2.0);
  EXPECT_EQ(s.max, 9.0);
  const FrameSpread none = spreadOf({});
  EXPECT_EQ(none.max, 0.0);
}

TEST(Percentile, NearestRank) {
  const std::vector<double> tens = {10, 1, 9, 2, 8, 3, 7, 4, 6, 5};  // unsorted on purpose
  EXPECT_EQ(percentile(tens, 50.0), 5.0);
  EXPECT_EQ(percentile(tens, 99.0), 10.0);
  EXPECT_EQ(percentile(tens, 100.0), 10.0);
  EXPECT_EQ(percentile(tens, 0.0), 1.0);
  EXPECT_EQ(percentile(tens, 10.0), 1.0);
  EXPECT_EQ(percentile(tens, 11.0), 2.0);
  EXPECT_EQ(percentile({4.0}, 50.0), 4.0);
  EXPECT_EQ(percentile({}, 50.0), 0.0);
  // p99 of 1000 frames is the 990th smallest: one slow frame in a hundred shows.
  std::vector<double> frames(1000, 1.0);
  for (int i = 0; i < 11; ++i) frames[size_t(i * 90)] = 20.0;
  EXPECT_EQ(percentile(frames, 99.0), 20.0);
  EXPECT_EQ(percentile(frames, 50.0), 1.0);
}

}  // namespace
}  // namespace crumple::app
