// Hostile and careless input through the built binary: files that are not regular files or are
// too large, set-ups out of range, outputs that cannot be written, option values that are not
// decimals or carry control characters. Each is refused in one line naming the file, quickly, and
// leaves every existing output as it was.
#include "cli_fixture.hpp"
#include "export_cars.hpp"
#include "replay_bytes.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <thread>

namespace {

using namespace crumple::cli;
using Clock = std::chrono::steady_clock;

class Hostile : public Cli {
 protected:
  // A refused run: `status`, one line naming `what`, within `seconds` of wall time. The game's own
  // refusal takes under 0.1 s; the bound leaves room for the shell, timeout(1) and a sanitizer
  // build on a loaded machine, and still catches a hang or an endless read.
  Outcome expectQuickRefusal(const std::vector<std::string>& args, int status, const std::string& what,
                             double seconds = 2.0) const {
    const Clock::time_point start = Clock::now();
    const Outcome r = run(args);
    const double took = std::chrono::duration<double>(Clock::now() - start).count();
    EXPECT_EQ(r.status, status) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << "stderr should name " << what << ": " << r.err;
    EXPECT_LT(took, seconds) << r.err;
    return r;
  }

  fs::path fifo(const std::string& name) const {
    const fs::path path = dir / name;
    EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0);
    return path;
  }

  fs::path exportCar(const std::string& name) const {
    const fs::path model = dir / name;
    EXPECT_TRUE(crumple::tools::writeExportCar(crumple::tools::ExportKind::FacingPlusX, model.string()));
    return model;
  }
};

TEST_F(Hostile, FilesThatAreNotRegularFilesAreRefusedAtOnce) {
  expectQuickRefusal({"--replay", "/dev/zero", "--headless"}, 2, "/dev/zero: the replay is a character device");
  const fs::path replayFifo = fifo("r.replay");
  expectQuickRefusal({"--replay", replayFifo.string(), "--headless"}, 2, replayFifo.string() + ": the replay is a FIFO");
  fs::create_directory(dir / "folder.replay");
  expectQuickRefusal({"--replay", (dir / "folder.replay").string(), "--headless"}, 2, "folder.replay: the replay is a directory");

  const fs::path model = exportCar("mycar.glb");
  const fs::path sidecarFifo = fifo("mycar.car.json");
  expectQuickRefusal({"--car", model.string(), "--headless", "--frames", "1"}, 2, sidecarFifo.string() + ": the sidecar is a FIFO");
  fs::remove(sidecarFifo);
  fs::create_symlink("/dev/zero", sidecarFifo);
  expectQuickRefusal({"--car", model.string(), "--headless", "--frames", "1"}, 2, sidecarFifo.string() + ": the sidecar is a character device");

  // The settings are read by windowed runs, before any window opens.
  fs::create_directories(dir / "config" / "crumple");
  const fs::path settings = fifo("config/crumple/settings.json");
  expectQuickRefusal({"--frames", "1"}, 2, settings.string() + ": the settings file is a FIFO");
}

TEST_F(Hostile, AGltfBufferThatIsAFifoIsRefusedAtOnce) {
  fifo("buffer.bin");
  const fs::path model = dir / "fifo.gltf";
  std::ofstream(model) << R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "buffer.bin", "byteLength": 36}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
  expectQuickRefusal({"--car", model.string(), "--headless", "--frames", "1"}, 2, "buffer.bin: the file the model refers to is a FIFO");
}

TEST_F(Hostile, AReplaysRecordedCarMustBeARegularFile) {
  const fs::path replay = dir / "r.replay";
  report({"--scenario", "wall", "--frames", "5", "--record", replay.string()});
  ASSERT_TRUE(fs::exists(replay));
  // The recorded car path now names /dev/zero: its hash is read from it, bounded, and refused.
  const std::string bytes = slurp(replay);
  const fs::path link = dir / "car.glb";
  fs::create_symlink("/dev/zero", link);
  std::ofstream(replay, std::ios::binary | std::ios::trunc) << crumple::testing_support::withSetUpField(bytes, "car", link.string());
  expectQuickRefusal({"--replay", replay.string(), "--headless"}, 2, link.string() + ": the car model is a character device");
}

TEST_F(Hostile, SidecarValuesOutsideWhatACarCanBeAreRefused) {
  const fs::path model = exportCar("mycar.glb");
  const fs::path sidecar = dir / "mycar.car.json";
  for (const auto& [text, what] : std::vector<std::pair<std::string, std::string>>{
           {R"({"length": 1e309})", "(file): not valid JSON"},
           {R"({"stiffness": {"front": 1e3, "rear": 1e6, "left": 1e6, "right": 1e6, "roof": 1e6}})", "stiffness.front"},
           {R"({"mass": 60000})", "mass"}}) {
    std::ofstream(sidecar, std::ios::trunc) << text;
    expectRefused({"--car", model.string()}, sidecar.string() + ": " + what);
  }
}

TEST_F(Hostile, NumbersAreStrictDecimalsAndEchoedValuesStayOnOneLine) {
  expectRefused({"--frames", "+5"}, "--frames: expected a whole number, got '+5'");
  expectRefused({"--frames", " 5"}, "--frames");
  expectRefused({"--car-length", "0x10"}, "--car-length: expected a decimal number");
  expectRefused({"--car-length", "inf"}, "--car-length");
  expectRefused({"--car-forward", "x"}, "--car-forward");
  expectRefused({"--scenario", "wall\nsecond line\x1b[2J"}, "wall\\nsecond line\\x1b[2J");
  // Decimals as the contract writes them still pass.
  const json j = report({"--scenario", "wall", "--frames", "2", "--speed", "2.5e1", "--car-length", "4.20"});
  EXPECT_NEAR(j["cars"][0]["body_size"][2].get<double>(), 4.2, 1e-3);
}

TEST_F(Hostile, OutputsThatAreNotRegularFilesAreRefusedBeforeTheRun) {
  fs::create_directory(dir / "folder.json");
  // 100 000 frames would take minutes: the refusal comes before any of them.
  expectQuickRefusal({"--headless", "--scenario", "wall", "--frames", "100000", "--report", (dir / "folder.json").string()}, 1,
                     "folder.json: cannot write the report there: it is a directory");
  fs::create_symlink("/dev/full", dir / "full.csv");
  expectQuickRefusal({"--headless", "--frames", "100000", "--frame-times", (dir / "full.csv").string()}, 1,
                     "full.csv: cannot write the frame times there: it is a character device");
  fs::create_symlink("/dev/full", dir / "full.png");
  expectQuickRefusal({"--frames", "100000", "--screenshot", (dir / "full.png").string()}, 1,
                     "full.png: cannot write the screenshot there: it is a character device");
}

TEST_F(Hostile, ARefusedRunLeavesEveryExistingOutputByteIdentical) {
  const std::vector<std::pair<std::string, std::string>> outputs = {
      {"--audio-out", "a.wav"}, {"--report", "r.json"}, {"--record", "x.replay"}, {"--frame-times", "t.csv"}};
  std::vector<std::string> args = {"--headless", "--frames", "30", "--car", (dir / "missing.glb").string()};
  for (const auto& [option, name] : outputs) {
    std::ofstream(dir / name) << "old " << name;
    args.insert(args.end(), {option, (dir / name).string()});
  }
  expectQuickRefusal(args, 2, "missing.glb", 5.0);
  for (const auto& [option, name] : outputs) EXPECT_EQ(slurp(dir / name), "old " + name) << option;
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "no temporary file left: " << entry.path();
}

// Killed half way, a run leaves the old WAV as it was and nothing beside it.
TEST_F(Hostile, AKilledRunLeavesTheOldWav) {
  const fs::path wav = dir / "a.wav";
  std::ofstream(wav) << "old sound";
  const std::string command = "exec " + this->command({"--headless", "--scenario", "wall", "--frames", "100000", "--audio-out", wav.string()});
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));
  // The shell became timeout(1), which passes the signal on to the game.
  ::kill(child, SIGTERM);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_EQ(slurp(wav), "old sound");
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

// Any body fitted to a car's size drives and dents; outside those sizes the refusal says the size
// and what fixes it, never a physics settings message.
TEST_F(Hostile, AnyCarThatFitsDrivesAndDentsAndOthersAreToldWhatFixesThem) {
  const fs::path box = dir / "box.glb";
  ASSERT_TRUE(crumple::tools::writeBoxCar({1.68f, 1.26f, 4.2f}, box.string()));
  const json j = report({"--car", box.string(), "--scenario", "wall", "--speed", "25", "--frames", "240"});
  ASSERT_EQ(j.value("cars", json::array()).size(), 1u);
  EXPECT_EQ(j["cars"][0]["model_wheels"], 0);
  EXPECT_GE(j["cars"][0]["crush"]["front"].get<double>(), 0.15);
  EXPECT_GE(j["cars"][0]["max_displacement"].get<double>(), 0.15);

  for (const char* length : {"0.5", "8"}) {
    SCOPED_TRACE(length);
    const Outcome r = expectQuickRefusal({"--car-length", length, "--headless", "--frames", "1"}, 2,
                                         "a car must be 2.5-7.0 m long, 1.2-3.2 m wide and 0.7-2.8 m high", 5.0);
    EXPECT_NE(r.err.find(std::string("fitted to ") + (length[0] == '0' ? "0.50" : "8.00") + " m long"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--car-length "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(" fits it"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("VehicleSettings"), std::string::npos) << r.err;
  }
  // A plate wider than a car and thinner than one cannot be a car at any length or facing.
  ASSERT_TRUE(crumple::tools::writeBoxCar({4.0f, 0.1f, 4.2f}, (dir / "plate.glb").string()));
  expectQuickRefusal({"--car", (dir / "plate.glb").string(), "--headless", "--frames", "1"}, 2, "no length makes these proportions", 5.0);
}

}  // namespace
