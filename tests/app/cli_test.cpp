// End to end through the built `crumple` binary, headless (one windowed race aside): the command line, the exit status, the
// one-line errors and the report are the contract (docs/CONTRACT.md), so they are checked as a user sees
// them. Every run is under `timeout`, so a hang fails the test instead of blocking CI.
#include "cli_fixture.hpp"
#include "export_cars.hpp"

#include <stb_image.h>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

namespace {

using namespace crumple::cli;

TEST_F(Cli, HeadonDentsBothFronts) {
  const json j = report({"--scenario", "headon", "--frames", "240"});
  ASSERT_EQ(j.at("cars").size(), 2u);
  EXPECT_EQ(j.at("frames"), 240);
  EXPECT_NEAR(j.at("sim_seconds").get<double>(), 4.0, 1e-9) << "240 frames of exactly 1/60 s";
  for (int car = 0; car < 2; ++car) {
    const json& c = j["cars"][car];
    EXPECT_GT(c.at("impacts").get<int>(), 0) << "car " << car;
    EXPECT_GT(c.at("max_displacement").get<double>(), 0.0) << "car " << car;
    EXPECT_GT(c.at("dent_centroid")[2].get<double>(), 0.0) << "car " << car << " should be dented at the front";
  }
  EXPECT_TRUE(j.at("deform").at("enabled").get<bool>());
  EXPECT_GT(j.at("deform").at("impacts").get<int>(), 0);
  // 16 lowercase hex digits (64 bits), and a function of the state: one frame less is another state.
  ASSERT_TRUE(j.at("state_hash").is_string());
  const std::string hash = j["state_hash"];
  EXPECT_EQ(hash.size(), 16u);
  EXPECT_EQ(hash.find_first_not_of("0123456789abcdef"), std::string::npos) << hash;
  EXPECT_NE(report({"--scenario", "headon", "--frames", "239"}, "shorter.json")["state_hash"], hash);
  RecordProperty("max_displacement_car0", std::to_string(j["cars"][0]["max_displacement"].get<double>()));
}

TEST_F(Cli, DeformationDoesNotChangeThePhysics) {
  const json on = report({"--scenario", "headon", "--frames", "240"}, "on.json");
  const json off = report({"--scenario", "headon", "--frames", "240", "--no-deform"}, "off.json");
  ASSERT_TRUE(on.contains("state_hash") && off.contains("state_hash"));
  EXPECT_EQ(on["state_hash"], off["state_hash"]);
  EXPECT_FALSE(off["deform"]["enabled"].get<bool>());
  EXPECT_EQ(off["deform"]["impacts"], 0);
  for (const json& car : off["cars"]) {
    EXPECT_EQ(car["max_displacement"].get<double>(), 0.0);
    EXPECT_GT(car["impacts"].get<int>(), 0) << "physics still reports the crash";
  }
}

double crush(const json& car, const char* zone) { return car.at("crush").at(zone).get<double>(); }

// Issue targets of the crash model, measured as a user would: the scripted crashes of the game.
TEST_F(Cli, CrashesCrushAsTheCrashModelSays) {
  double previous = 0.0;
  for (const char* speed : {"15", "30", "50"}) {
    const json j = report({"--scenario", "headon", "--speed", speed, "--frames", "240"}, std::string("headon") + speed + ".json");
    for (int car = 0; car < 2; ++car) {
      const double front = crush(j["cars"][car], "front");
      std::printf("[ measured ] headon %s m/s car %d: front crush %.3f m\n", speed, car, front);
      EXPECT_GT(front, previous) << "crush grows with speed";
      if (std::string(speed) == "30") {
        EXPECT_GE(front, 0.35);
        EXPECT_LE(front, 1.3);
      }
    }
    previous = crush(j["cars"][0], "front");
    EXPECT_LE(j["deform"]["max_edge_stretch"].get<double>(), 3.0);
    EXPECT_LE(j["deform"]["max_area_stretch"].get<double>(), 3.0) << "head-on " << speed;
  }
  const json wall = report({"--scenario", "wall", "--speed", "30", "--frames", "240"}, "wall.json");
  EXPECT_GE(crush(wall["cars"][0], "front"), 0.6);
  EXPECT_LT(crush(wall["cars"][0], "roof"), 0.05);
  EXPECT_GT(wall["cars"][0]["damage"]["engine"].get<double>(), 0.2) << "a 30 m/s wall crash costs power";
  const json tbone = report({"--scenario", "tbone", "--speed", "15", "--frames", "240"}, "tbone.json");
  EXPECT_GE(crush(tbone["cars"][0], "front"), 0.1) << "the striker's front";
  EXPECT_GE(std::max(crush(tbone["cars"][1], "left"), crush(tbone["cars"][1], "right")), 0.1) << "the struck side";
  const json rear = report({"--scenario", "rear", "--speed", "15", "--frames", "240"}, "rear.json");
  EXPECT_GE(crush(rear["cars"][1], "rear"), 0.1);
  for (const json* j : {&wall, &tbone, &rear}) EXPECT_LE((*j)["deform"]["max_edge_stretch"].get<double>(), 3.0);
  for (const json* j : {&wall, &tbone, &rear}) EXPECT_LE((*j)["deform"]["max_area_stretch"].get<double>(), 3.0);
}

TEST_F(Cli, ScriptedCrashesHappenWithinThreeSeconds) {
  for (const char* scenario : {"headon", "wall", "tbone", "rear"}) {
    const json j = report({"--scenario", scenario, "--speed", "15", "--frames", "180"}, std::string(scenario) + ".json");
    EXPECT_GT(crush(j["cars"][0], "front"), 0.05) << scenario;
  }
}

TEST_F(Cli, DamageChangesHandlingAndBreaksThings) {
  const json clean = report({"--scenario", "pull", "--speed", "0", "--frames", "900"}, "pull0.json");
  // At its own speed (23 m/s) the post bends the wheel: measured toe 2.7 degrees, drift +23.7.
  const json bent = report({"--scenario", "pull", "--frames", "900"}, "pull.json");
  ASSERT_TRUE(clean["cars"][0]["drift_deg"].is_number());
  ASSERT_TRUE(bent["cars"][0]["drift_deg"].is_number());
  std::printf("[ measured ] pull drift: %.2f deg undamaged, %.2f deg after the post\n",
              clean["cars"][0]["drift_deg"].get<double>(), bent["cars"][0]["drift_deg"].get<double>());
  EXPECT_LT(std::abs(clean["cars"][0]["drift_deg"].get<double>()), 1.0);
  EXPECT_GE(bent["cars"][0]["drift_deg"].get<double>(), 15.0) << "pulled towards the damaged front-left";
  EXPECT_GT(bent["cars"][0]["damage"]["wheels"][0]["toe_deg"].get<double>(), 1.0);
  EXPECT_FALSE(bent["cars"][0]["damage"]["wheels"][0]["detached"].get<bool>()) << "bent, not torn off";
  // Until the window is over there is no figure.
  const json early = report({"--scenario", "pull", "--speed", "20", "--frames", "300"}, "pull-early.json");
  EXPECT_TRUE(early["cars"][0]["drift_deg"].is_null());
  const json hard = report({"--scenario", "headon", "--speed", "60", "--frames", "240"}, "headon60.json");
  int lost = 0;
  for (const json& car : hard["cars"]) {
    lost += car["damage"]["detached_parts"].get<int>();
    for (const json& wheel : car["damage"]["wheels"]) lost += wheel["detached"].get<bool>() ? 1 : 0;
  }
  EXPECT_GE(lost, 1) << "a 60 m/s head-on tears something off";
}

bool lost(const json& car, const char* part) {
  const json& off = car.at("damage").at("parts_off");
  return std::find(off.begin(), off.end(), part) != off.end();
}

// The default car's named nodes (front_bumper, hood, door_fl, ...) are its detachable parts.
TEST_F(Cli, BodyPartsComeOffAtTheirThresholds) {
  const json hard = report({"--scenario", "headon", "--speed", "60", "--frames", "240"}, "headon60.json");
  const json soft = report({"--scenario", "headon", "--speed", "15", "--frames", "240"}, "headon15.json");
  const json wall = report({"--scenario", "wall", "--speed", "30", "--frames", "240"}, "wall30.json");
  for (int car = 0; car < 2; ++car) {
    std::printf("[ measured ] head-on car %d: parts off at 60 m/s %d (front crush %.2f m), at 15 m/s %d (%.2f m)\n", car,
                hard["cars"][car]["damage"]["detached_parts"].get<int>(), crush(hard["cars"][car], "front"),
                soft["cars"][car]["damage"]["detached_parts"].get<int>(), crush(soft["cars"][car], "front"));
    EXPECT_GE(hard["cars"][car]["damage"]["detached_parts"].get<int>(), 1);
    EXPECT_EQ(hard["cars"][car]["damage"]["detached_parts"].get<int>(), int(hard["cars"][car]["damage"]["parts_off"].size()));
    EXPECT_EQ(soft["cars"][car]["damage"]["detached_parts"].get<int>(), 0) << "0.33 m does not reach the bumper's 0.35 m";
  }
  EXPECT_TRUE(lost(wall["cars"][0], "front_bumper"));
  EXPECT_FALSE(lost(wall["cars"][0], "rear_bumper"));
  EXPECT_FALSE(lost(wall["cars"][0], "door_rl"));
  const json off = report({"--scenario", "headon", "--speed", "60", "--frames", "240", "--no-deform"}, "headon60-off.json");
  EXPECT_EQ(off["state_hash"], hard["state_hash"]) << "parts and their debris are physics state";
  EXPECT_EQ(off["cars"][0]["damage"], hard["cars"][0]["damage"]);
}

// Issue 29's targets through the binary: a glance crushes by its normal speed and scrapes; a wall
// crash breaks the headlights, a head-on the windscreens; glass, scrapes and hanging parts are
// physics state (the same with --no-deform).
TEST_F(Cli, GlancesScrapeAndGlassBreaksAsPhysicsState) {
  const auto side = [](const json& car) { return std::max(crush(car, "left"), crush(car, "right")); };
  const json glance = report({"--scenario", "swipe", "--speed", "30", "--angle", "15", "--seed", "4", "--frames", "240"}, "s15.json");
  const json square = report({"--scenario", "swipe", "--speed", "30", "--angle", "45", "--seed", "4", "--frames", "240"}, "s45.json");
  std::printf("[ measured ] swipe 30 m/s: side crush %.3f m at 15 deg, %.3f m at 45 deg; scraped %.3f m^2 at 15 deg\n",
              side(glance["cars"][0]), side(square["cars"][0]), glance["cars"][0]["damage"]["scraped_m2"].get<double>());
  EXPECT_LE(side(glance["cars"][0]), 0.5 * side(square["cars"][0]));
  EXPECT_GT(side(square["cars"][0]), 0.1);
  EXPECT_GT(glance["cars"][0]["damage"]["scraped_m2"].get<double>(), 0.0);
  // Where: tracks along the side that met the wall (the left, +x), at most 8.
  const json& strokes = glance["cars"][0]["damage"]["scrape_strokes"];
  ASSERT_FALSE(strokes.empty());
  EXPECT_LE(strokes.size(), 8u);
  for (const json& stroke : strokes) {
    EXPECT_EQ(stroke["zone"], "left") << stroke;
    EXPECT_GT(stroke["from"][0].get<double>(), 0.5) << stroke;
    EXPECT_GT(stroke["width"].get<double>(), 0.0) << stroke;
  }
  const auto broken = [](const json& car, const std::string& word) {
    int count = 0;
    for (const json& name : car["damage"]["broken"]) count += name.get<std::string>().find(word) != std::string::npos;
    return count;
  };
  const json wall = report({"--scenario", "wall", "--speed", "30", "--seed", "4", "--frames", "240"}, "w30.json");
  EXPECT_EQ(broken(wall["cars"][0], "headlight"), 2);
  const json headon = report({"--scenario", "headon", "--speed", "30", "--seed", "4", "--frames", "240"}, "h30.json");
  for (const json& car : headon["cars"]) EXPECT_EQ(broken(car, "windscreen"), 1);
  const json hard = report({"--scenario", "headon", "--speed", "50", "--seed", "4", "--frames", "240"}, "h50.json");
  for (const json& car : hard["cars"])
    EXPECT_TRUE(!car["damage"]["hanging_parts"].empty() || car["damage"]["detached_parts"].get<int>() >= 1);
  const json off = report({"--scenario", "swipe", "--speed", "30", "--angle", "15", "--seed", "4", "--frames", "240", "--no-deform"}, "s15-off.json");
  EXPECT_EQ(off["state_hash"], glance["state_hash"]);
  EXPECT_EQ(off["cars"][0]["damage"], glance["cars"][0]["damage"]);
  EXPECT_EQ(run({"--scenario", "swipe", "--angle", "0", "--headless"}).status, 2);
}

TEST_F(Cli, DeformationDoesNotChangeACrushedCarsPhysics) {
  const json on = report({"--scenario", "pull", "--speed", "20", "--frames", "600"}, "on.json");
  const json off = report({"--scenario", "pull", "--speed", "20", "--frames", "600", "--no-deform"}, "off.json");
  EXPECT_EQ(on["state_hash"], off["state_hash"]);
  EXPECT_EQ(on["cars"][0]["crush"], off["cars"][0]["crush"]) << "crush is physics state, drawn or not";
}

// The pile-up scrapes and hits (sparks), and its cars slide (tyre smoke, skid marks); switching all
// of that off changes nothing in the physics, headless or drawn in a window.
TEST_F(Cli, EffectsDoNotChangeThePhysics) {
  const json on = report({"--scenario", "pileup", "--frames", "240"}, "on.json");
  const json off = report({"--scenario", "pileup", "--frames", "240", "--no-effects"}, "off.json");
  ASSERT_TRUE(on.contains("effects") && off.contains("effects"));
  EXPECT_TRUE(on["effects"]["enabled"].get<bool>());
  EXPECT_GT(on["effects"]["sparks"].get<long>(), 0);
  EXPECT_GT(on["effects"]["smoke_puffs"].get<long>(), 0);
  EXPECT_GT(on["effects"]["skid_points"].get<long>(), 0);
  EXPECT_FALSE(off["effects"]["enabled"].get<bool>());
  EXPECT_EQ(off["effects"]["sparks"], 0);
  EXPECT_EQ(off["effects"]["skid_points"], 0);
  EXPECT_EQ(on["state_hash"], off["state_hash"]);

  ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "needs a display: ./scripts/test runs ctest under xvfb-run";
  std::vector<std::string> hashes;
  for (const char* effects : {"", "--no-effects"}) {
    const fs::path path = dir / (std::string("window") + effects + ".json");
    std::vector<std::string> args{"--scenario", "wall", "--speed", "25", "--fast-forward", "60", "--frames", "10",
                                  "--width", "426", "--height", "240", "--report", path.string()};
    if (*effects) args.push_back(effects);
    const Outcome r = run(args);
    ASSERT_EQ(r.status, 0) << r.err;
    const json j = json::parse(slurp(path));
    if (!*effects) {
      EXPECT_GT(j["effects"]["sparks"].get<long>(), 0) << "the wall crash sparks";
    }
    hashes.push_back(j["state_hash"]);
  }
  EXPECT_EQ(hashes[0], hashes[1]);
}

TEST_F(Cli, IdenticalRunsGiveTheSameStateHash) {
  const json a = report({"--scenario", "pileup", "--frames", "180", "--seed", "3"}, "a.json");
  const json b = report({"--scenario", "pileup", "--frames", "180", "--seed", "3"}, "b.json");
  ASSERT_TRUE(a.contains("state_hash") && b.contains("state_hash"));
  EXPECT_EQ(a["state_hash"], b["state_hash"]);
  EXPECT_EQ(a["cars"].size(), 8u);
}

// One row of --frame-times.
struct FrameRow {
  long frame = 0, impacts = 0, events = 0;
  double ms = 0, warp = 0, upload = 0, physics = 0, scene = 0, render = 0, swap = 0, cpu = 0, redraw = 0;
  // The parts timed one after another in the frame's thread (redraw_ms is not one: it may run
  // beside the present).
  double sequential() const { return physics + warp + upload + scene + render + swap; }
};

// The rows of a --frame-times file, its header checked.
std::vector<FrameRow> frameRows(const fs::path& csv) {
  std::istringstream in(slurp(csv));
  std::string line;
  EXPECT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "frame,ms,warp_ms,upload_ms,impacts,physics_ms,scene_ms,render_ms,swap_ms,cpu_ms,events,redraw_ms");
  std::vector<FrameRow> rows;
  while (std::getline(in, line)) {
    FrameRow r;
    const int read = std::sscanf(line.c_str(), "%ld,%lf,%lf,%lf,%ld,%lf,%lf,%lf,%lf,%lf,%ld,%lf", &r.frame, &r.ms, &r.warp, &r.upload,
                                 &r.impacts, &r.physics, &r.scene, &r.render, &r.swap, &r.cpu, &r.events, &r.redraw);
    EXPECT_EQ(read, 12) << line;
    rows.push_back(r);
  }
  return rows;
}

TEST_F(Cli, FrameTimesBreakDownEveryFrame) {
  const fs::path csv = dir / "frames.csv";
  const json j = report({"--scenario", "headon", "--frames", "120", "--frame-times", csv.string()});
  long events = 0, redraws = 0;
  const std::vector<FrameRow> rows = frameRows(csv);
  for (size_t i = 0; i < rows.size(); ++i) {
    const FrameRow& r = rows[i];
    EXPECT_EQ(r.frame, long(i));
    // The parts are timed inside the frame, one after another: together no longer than it.
    EXPECT_LE(r.sequential(), r.ms * 1.0001 + 1e-3) << "frame " << i;
    EXPECT_EQ(r.scene + r.render + r.swap, 0.0) << "headless: nothing is drawn";
    // Headless, a frame's redraws run beside the next frame's physics and are counted in the frame
    // that waits for them: their span is within those two frames.
    EXPECT_LE(r.redraw, r.ms + (i > 0 ? rows[i - 1].ms : 0.0) + 1e-3) << "frame " << i;
    EXPECT_GE(r.cpu, 0.0);
    events += r.events;
    redraws += r.impacts;
  }
  EXPECT_EQ(rows.size(), 120u);
  // Every frame was recorded (no fast-forward), so the columns add up to the report's counts.
  EXPECT_EQ(events, j["cars"][0]["impacts"].get<long>() + j["cars"][1]["impacts"].get<long>());
  EXPECT_EQ(redraws, j["deform"]["impacts"].get<long>());
  EXPECT_GT(events, 0);
}

// Every report has the deformation's per-frame budget (the frame-times' warp + upload), the lag of
// the drawn crush behind physics and the levels of detail, headless too.
TEST_F(Cli, HeadlessReportHasTheDeformationBudgetLagAndLevels) {
  const fs::path csv = dir / "frames.csv";
  const json j = report({"--scenario", "headon", "--speed", "30", "--frames", "90", "--frame-times", csv.string()});
  const json& deform = j.at("deform");
  double slowest = 0.0;
  for (const FrameRow& r : frameRows(csv)) slowest = std::max(slowest, r.warp + r.upload);
  for (const char* key : {"frame_ms", "frame_cpu_ms"}) {
    const json& s = deform.at(key);
    for (const char* p : {"p50", "p99", "max"}) EXPECT_TRUE(s.at(p).is_number_float()) << key << "." << p;
    EXPECT_LE(s["p50"].get<double>(), s["p99"].get<double>()) << key;
    EXPECT_LE(s["p99"].get<double>(), s["max"].get<double>()) << key;
  }
  EXPECT_GT(deform["frame_cpu_ms"]["max"].get<double>(), 0.0) << "the crash redrew the bodies";
  EXPECT_NEAR(deform["frame_ms"]["max"].get<double>(), slowest, 1e-3 * slowest + 1e-4);
  // Headless, a crush is drawn with the next frame's change, beside the frame after: two frames late.
  EXPECT_EQ(deform.at("lag_frames_max"), 2);
  const json& lod = j.at("lod");
  ASSERT_TRUE(lod.at("levels").is_number_integer());
  ASSERT_GE(lod["levels"].get<int>(), 1);
  ASSERT_EQ(lod.at("vertices").size(), lod["levels"].get<size_t>());
  ASSERT_EQ(lod.at("frames").size(), lod["levels"].get<size_t>());
  EXPECT_EQ(lod["vertices"][0], j["cars"][0]["vertices"]) << "level 0 is full detail";
  for (size_t level = 1; level < lod["vertices"].size(); ++level)
    EXPECT_LT(lod["vertices"][level].get<long>(), lod["vertices"][level - 1].get<long>()) << "level " << level;
  for (const json& frames : lod["frames"]) EXPECT_EQ(frames, 0) << "headless: nothing is drawn";
}

// With a window, a frame's crush redraws run beside the present of the frame before (on a helper
// thread): the bodies drawn must still be the headless run's, bit for bit, and every redraw be
// counted in the frame whose physics asked for it.
TEST_F(Cli, WindowedRedrawsDrawTheHeadlessBodies) {
  ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "needs a display: ./scripts/test runs ctest under xvfb-run";
  const std::vector<std::string> crash = {"--scenario", "headon", "--speed", "30", "--frames", "90", "--mute"};
  const json headless = report(crash, "headless.json");
  const fs::path csv = dir / "windowed.csv", windowedReport = dir / "windowed.json";
  std::vector<std::string> windowed = crash;
  windowed.insert(windowed.end(), {"--width", "427", "--height", "240", "--no-vsync", "--frame-times", csv.string(), "--report",
                                   windowedReport.string()});
  const Outcome r = run(windowed);
  ASSERT_EQ(r.status, 0) << r.err;
  const json drawn = json::parse(slurp(windowedReport));
  ASSERT_EQ(drawn["cars"].size(), 2u);
  for (size_t car = 0; car < 2; ++car)
    EXPECT_EQ(drawn["cars"][car]["body_hash"], headless["cars"][car]["body_hash"]) << "car " << car;
  EXPECT_GT(drawn["deform"]["impacts"].get<long>(), 0);
  EXPECT_EQ(drawn["deform"]["impacts"], headless["deform"]["impacts"]);
  long redraws = 0, framesWithRedrawTime = 0;
  for (const FrameRow& row : frameRows(csv)) {
    EXPECT_LE(row.sequential(), row.ms * 1.0001 + 1e-3) << "frame " << row.frame;
    redraws += row.impacts;
    framesWithRedrawTime += row.impacts > 0 && row.redraw > 0.0;
  }
  EXPECT_EQ(redraws, drawn["deform"]["impacts"].get<long>());
  EXPECT_GT(framesWithRedrawTime, 0);
}

TEST_F(Cli, WallCrashDentsOnlyCarZero) {
  const json j = report({"--scenario", "wall", "--frames", "150", "--speed", "25"});
  ASSERT_GE(j.at("cars").size(), 1u);
  EXPECT_GT(j["cars"][0]["impacts"].get<int>(), 0);
  EXPECT_GT(j["cars"][0]["dent_centroid"][2].get<double>(), 0.0);
}

TEST_F(Cli, HeadlessRaceReportsLapsAndPositions) {
  // A one-lap race run long enough to finish: the 3 s countdown and 90 s for a lap the AI drives in
  // well under a minute. Every car has then completed exactly the one lap: a lap counter that never
  // counts reports 0, one that counts checkpoints or keeps counting after the flag more than 1.
  const json j = report({"--frames", std::to_string(60 * (3 + 90)), "--opponents", "2", "--laps", "1"});
  ASSERT_EQ(j.at("cars").size(), 3u);
  std::vector<int> positions;
  for (const json& car : j["cars"]) {
    EXPECT_EQ(car["lap"], 1) << car["name"];
    positions.push_back(car["position"].get<int>());
  }
  std::sort(positions.begin(), positions.end());
  EXPECT_EQ(positions, (std::vector<int>{1, 2, 3}));
}

TEST_F(Cli, ARaceFieldHasEveryBodyStyleAndACrashTestOne) {
  // Car 0 is the player's hatchback; the AI cars take the sedan, the pickup and the hatchback in turn,
  // each with its own body (vertex count) and collision box (height: the pickup's cab is taller).
  const json race = report({"--frames", "1", "--opponents", "4"}, "race.json");
  ASSERT_EQ(race.at("cars").size(), 5u);
  const auto vertices = [&](const json& j, int car) { return j["cars"][car]["vertices"].get<long>(); };
  EXPECT_NE(vertices(race, 1), vertices(race, 0)) << "sedan";
  EXPECT_NE(vertices(race, 2), vertices(race, 0)) << "pickup";
  EXPECT_NE(vertices(race, 2), vertices(race, 1));
  EXPECT_EQ(vertices(race, 3), vertices(race, 0)) << "the hatchback again";
  EXPECT_EQ(vertices(race, 4), vertices(race, 1)) << "then the sedan";
  EXPECT_NE(race["cars"][2]["body_size"], race["cars"][0]["body_size"]);
  const json pileup = report({"--scenario", "pileup", "--frames", "1"}, "pileup.json");
  for (const json& car : pileup["cars"]) EXPECT_EQ(car["vertices"], pileup["cars"][0]["vertices"]) << car["name"];
}

TEST_F(Cli, BadOptionValuesAreRefused) {
  expectRefused({"--speed", "abc"}, "--speed");
  expectRefused({"--scenario", "headon", "--speed", "0"}, "--speed");
  expectRefused({"--overlap", "1.5"}, "--overlap");
  expectRefused({"--frames", "-3"}, "--frames");
  expectRefused({"--tolerance", "1,2"}, "--tolerance");
  expectRefused({"--k", "nan"}, "--k");
  expectRefused({"--scenario", "drag"}, "--scenario");
  expectRefused({"--no-such-option"}, "--no-such-option");
  // Only known once the scenario is built: headon has two cars.
  expectRefused({"--scenario", "headon", "--follow", "2"}, "--follow");
}

TEST_F(Cli, MissingCarModelIsRefusedNamingTheFile) {
  expectRefused({"--car", "/nonexistent/car.glb"}, "/nonexistent/car.glb");
}

TEST_F(Cli, TextFileAsCarModelIsRefusedNamingTheFile) {
  for (const char* name : {"notacar.glb", "notacar.gltf", "notes.txt"}) {
    const fs::path path = dir / name;
    std::ofstream(path) << "this is not a car model\n";
    expectRefused({"--car", path.string()}, path.string());
  }
}

// The race as a player sees it: the HUD's text block in the top-left corner and the minimap's
// translucent panel in the top-right, drawn over the scene.
TEST_F(Cli, RaceScreenshotShowsTheHud) {
  ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "needs a display: ./scripts/test runs ctest under xvfb-run";
  const fs::path shot = dir / "race.png";
  const Outcome r = run({"--scenario", "race", "--frames", "20", "--width", "640", "--height", "360", "--screenshot",
                         shot.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  int width = 0, height = 0, channels = 0;
  stbi_uc* pixels = stbi_load(shot.string().c_str(), &width, &height, &channels, 3);
  ASSERT_NE(pixels, nullptr) << shot;
  ASSERT_EQ(width, 640);
  ASSERT_EQ(height, 360);
  auto count = [&](int x0, int y0, int x1, int y1, auto&& predicate) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += predicate(pixels + 3 * (y * width + x));
    return n;
  };
  auto white = [](const stbi_uc* p) { return p[0] > 220 && p[1] > 220 && p[2] > 220; };
  // Text: speed, gear, lap, best lap, position, damage, fps - hundreds of white glyph pixels, where
  // the sky has at most the odd bright cloud edge.
  const int textPixels = count(10, 10, 300, 150, white);
  const int skyWhite = count(320, 0, 440, 60, white);
  // The minimap panel darkens the sky behind it (sky blue is about 133,173,224).
  auto darkened = [](const stbi_uc* p) { return p[2] < 190; };
  const int minimapDark = count(640 - 16 - 150, 30, 640 - 30, 40, darkened);
  stbi_image_free(pixels);
  EXPECT_GT(textPixels, 400);
  EXPECT_LT(skyWhite, textPixels / 20);
  EXPECT_GT(minimapDark, 1000);
}

// Users' cars, as exported by others (tools/export_cars.hpp): each is fitted (a real car's length,
// longer than wide), drives on its own four wheels and dents at the front in a 25 m/s wall crash.
// The current warp dents near the contact points on the collision box; a body whose skin lies
// a few centimetres inside the box's corners (the chamfered nose of the low-poly toy) dents less.
TEST_F(Cli, ExportedCarsFitAndDentAtTheFront) {
  for (const crumple::tools::ExportCar& car : crumple::tools::exportCars()) {
    SCOPED_TRACE(car.name);
    const fs::path model = dir / (std::string(car.name) + ".glb");
    ASSERT_TRUE(crumple::tools::writeExportCar(car.kind, model.string()));
    const json j = report({"--car", model.string(), "--scenario", "wall", "--speed", "25", "--frames", "240"});
    ASSERT_EQ(j.at("cars").size(), 1u);
    const json& c = j["cars"][0];
    const std::vector<double> size = c.at("body_size").get<std::vector<double>>();
    ASSERT_EQ(size.size(), 3u);
    EXPECT_GT(size[2], 1.5 * size[0]) << "longer than wide";
    EXPECT_GE(size[2], 3.0);
    EXPECT_LE(size[2], 6.0);
    EXPECT_EQ(c.at("model_wheels"), 4);
    EXPECT_GE(c.at("vertices").get<long>(), c.at("vertices_loaded").get<long>());
    EXPECT_GT(c.at("impacts").get<int>(), 0);
    // The crush reaches back through the crumple zone, so the moved vertices' centre lies in the
    // front quarter rather than at the bumper.
    EXPECT_GT(c.at("dent_centroid")[2].get<double>(), 0.25 * size[2]) << "dented at the front";
    EXPECT_GE(c.at("max_displacement").get<double>(), 0.15);
    EXPECT_GT(c.at("crush").at("front").get<double>(), 0.15);
    EXPECT_EQ(c.at("damage").at("detached_parts"), 0) << "it names no bumper, bonnet or doors: nothing to come off";
    // Its triangles as exported (slivers along curved outlines, tyres and seats in the body) crush
    // without spikes.
    EXPECT_LE(j["deform"]["max_edge_stretch"].get<double>(), 3.0);
    EXPECT_LE(j["deform"]["max_area_stretch"].get<double>(), 3.0);
  }
}

// The detailed export (seats, open windows, four tyres in one primitive, slivers along its rounded
// nose) in the head-ons of the crash model's targets: no triangle's area or edge more than 3x its own.
TEST_F(Cli, TheDetailedExportCrushesWithoutSpikesInHeadOns) {
  const fs::path model = dir / "detailed.glb";
  ASSERT_TRUE(crumple::tools::writeExportCar(crumple::tools::ExportKind::Detailed, model.string()));
  for (const char* speed : {"15", "30", "50"}) {
    const json j = report({"--car", model.string(), "--scenario", "headon", "--speed", speed, "--seed", "4", "--frames", "240"});
    std::printf("[ measured ] detailed export, head-on %s m/s: edge stretch %.2f, area stretch %.2f\n", speed,
                j["deform"]["max_edge_stretch"].get<double>(), j["deform"]["max_area_stretch"].get<double>());
    EXPECT_GT(j["cars"][0]["max_displacement"].get<double>(), 0.15) << "head-on " << speed << ": crushed";
    EXPECT_LE(j["deform"]["max_edge_stretch"].get<double>(), 3.0) << "head-on " << speed;
    EXPECT_LE(j["deform"]["max_area_stretch"].get<double>(), 3.0) << "head-on " << speed;
  }
}

TEST_F(Cli, DefaultCarReportsItsFit) {
  const json j = report({"--scenario", "wall", "--frames", "2"});
  const json& c = j["cars"][0];
  // media/car.glb is the reference user car: wheel_fl..wheel_rr nodes, 4.25 m x 1.79 m (mirrors
  // stick out beyond that and must not widen the collision body).
  EXPECT_EQ(c.at("model_wheels"), 4);
  EXPECT_NEAR(c.at("body_size")[2].get<double>(), 4.25, 0.02);
  EXPECT_NEAR(c.at("body_size")[0].get<double>(), 1.79, 0.03);
}

TEST_F(Cli, BadCarOptionsAndSidecarsAreRefused) {
  expectRefused({"--car-forward", "+y"}, "--car-forward");
  expectRefused({"--car-length", "0"}, "--car-length");
  expectRefused({"--car-length", "abc"}, "--car-length");
  const fs::path model = dir / "mycar.glb";
  ASSERT_TRUE(crumple::tools::writeExportCar(crumple::tools::ExportKind::FacingPlusX, model.string()));
  const fs::path sidecar = dir / "mycar.car.json";
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {R"({"forward": "sideways"})", "forward"}, {R"({"mass": -1})", "mass"}, {"{nope", "JSON"}}) {
    std::ofstream(sidecar) << text;
    expectRefused({"--car", model.string()}, sidecar.string() + ": " + (field == "JSON" ? "(file)" : field));
  }
  // A good sidecar is used: the car is as long as it says.
  std::ofstream(sidecar) << R"({"length": 4.8, "forward": "+x"})";
  const json j = report({"--car", model.string(), "--frames", "2", "--scenario", "wall"});
  EXPECT_NEAR(j["cars"][0]["body_size"][2].get<double>(), 4.8, 1e-3);
}

TEST_F(Cli, HelpPrintsUsageAndExitsZero) {
  const Outcome r = run({"--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--scenario"), std::string::npos);
  EXPECT_TRUE(r.err.empty()) << r.err;
}

// A game started in the background (Cli::command, exec'd by the shell) with its turn pipes as
// descriptors 100 (read) and 101 (write); every other copy of the pipes is close-on-exec, so the
// test's closing an end is the only one.
pid_t startWithTurns(const Cli& cli, int turnRead, int turnWrite, std::vector<std::string> args) {
  args.insert(args.begin(), {"--turns", "100,101"});
  const std::string command = "exec " + cli.command(args);
  const pid_t pid = fork();
  if (pid == 0) {
    if (dup2(turnRead, 100) < 0 || dup2(turnWrite, 101) < 0) _exit(127);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

bool readableWithin(int fd, int milliseconds) {
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, milliseconds) == 1;
}

int exitStatus(pid_t pid) {
  int raw = 0;
  waitpid(pid, &raw, 0);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// The benchmark's arms take turns (--turns R,W): a frame only after a token, one token out after it.
TEST_F(Cli, TurnsGiveOneFramePerTokenAndABrokenRingNeverHangs) {
  int in[2], out[2];
  ASSERT_EQ(pipe2(in, O_CLOEXEC), 0);
  ASSERT_EQ(pipe2(out, O_CLOEXEC), 0);
  const fs::path first = dir / "turns.json";
  const pid_t game = startWithTurns(*this, in[0], out[1],
                                    {"--headless", "--scenario", "wall", "--frames", "4", "--report", first.string()});
  close(in[0]);
  close(out[1]);
  const char token = 1;
  for (int frame = 0; frame < 4; ++frame) {
    ASSERT_EQ(write(in[1], &token, 1), 1);
    ASSERT_TRUE(readableWithin(out[0], 30000)) << "no token back after frame " << frame;
    char back = 0;
    ASSERT_EQ(read(out[0], &back, 1), 1);
    // Headless frames take well under a millisecond: one that did not wait would be back by now
    // (after the last frame the game exits instead, and the pipe reads as closed).
    if (frame < 3) {
      EXPECT_FALSE(readableWithin(out[0], 500)) << "more than one frame for the token of frame " << frame;
    }
  }
  EXPECT_EQ(exitStatus(game), 0) << slurp(dir / "stderr");
  char extra = 0;
  EXPECT_EQ(read(out[0], &extra, 1), 0) << "a token after the last frame";
  close(in[1]);
  close(out[0]);
  EXPECT_EQ(json::parse(slurp(first)).at("frames"), 4);

  // The peer that would write the token is gone (the write end is closed): the game runs alone.
  ASSERT_EQ(pipe2(in, O_CLOEXEC), 0);
  ASSERT_EQ(pipe2(out, O_CLOEXEC), 0);
  const fs::path alone = dir / "alone.json";
  const pid_t orphan = startWithTurns(*this, in[0], out[1],
                                      {"--headless", "--scenario", "wall", "--frames", "30", "--report", alone.string()});
  for (const int fd : {in[0], in[1], out[0], out[1]}) close(fd);
  EXPECT_EQ(exitStatus(orphan), 0) << slurp(dir / "stderr");
  EXPECT_EQ(json::parse(slurp(alone)).at("frames"), 30);
}

}  // namespace
