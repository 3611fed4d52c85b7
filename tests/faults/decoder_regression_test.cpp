// The kept hostile files of the decoders' fuzz targets (scripts/fuzz), in tests/data/fuzz/replay,
// sidecar and settings: each must be refused in one printable line that names the file first.
#include "crumple/app/replay.hpp"
#include "crumple/app/user_settings.hpp"
#include "crumple/model/sidecar.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> keptFiles(const std::string& kind) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(CRUMPLE_TEST_DATA_DIR "/fuzz/" + kind)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Every kept file of the kind is refused by `read` in one line starting with `named(file)`.
void expectEachRefused(const std::string& kind, const std::function<void(const fs::path&)>& read,
                       const std::function<std::string(const fs::path&)>& named) {
  const std::vector<fs::path> files = keptFiles(kind);
  ASSERT_FALSE(files.empty()) << "no kept files in tests/data/fuzz/" << kind;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    try {
      read(file);
      ADD_FAILURE() << "accepted";
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(named(file) + ": ", 0), 0u) << message;
      const bool oneLine = std::none_of(message.begin(), message.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
      EXPECT_TRUE(oneLine) << "a control character in: " << message;
    }
  }
}

std::string itself(const fs::path& file) { return file.string(); }

TEST(KeptFindings, ReplaysAreRefused) {
  expectEachRefused("replay", [](const fs::path& f) { crumple::app::readReplay(f.string()); }, itself);
}

TEST(KeptFindings, SidecarsAreRefused) {
  // NAME.car.json is the sidecar of NAME.glb.
  const auto modelOf = [](const fs::path& f) { return f.parent_path() / (f.stem().stem().string() + ".glb"); };
  expectEachRefused("sidecar", [&](const fs::path& f) { crumple::model::readSidecar(modelOf(f).string()); }, itself);
}

TEST(KeptFindings, SettingsAreRefused) {
  expectEachRefused("settings", [](const fs::path& f) { crumple::app::loadSettings(f.string()); }, itself);
}

}  // namespace
