#include "crumple/files/atomic_output.hpp"
#include "crumple/files/bounded_read.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using namespace crumple::files;

std::string contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message of the FileError the read throws; "" when it reads.
std::string refusal(const fs::path& path, size_t limit = 1 << 20) {
  try {
    readBounded(path.string(), limit, "test file");
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

class Files : public ::testing::Test {
 protected:
  crumple::testing_support::TempDir temp{"crumple-files"};
  const fs::path& dir = temp.path();
};

TEST_F(Files, ReadsARegularFileWithinItsLimit) {
  std::ofstream(dir / "a.txt") << "hello";
  EXPECT_EQ(readTextBounded((dir / "a.txt").string(), 5, "test file"), "hello");
  const std::string over = refusal(dir / "a.txt", 4);
  EXPECT_NE(over.find("over the limit of 4"), std::string::npos) << over;
  EXPECT_EQ(over.rfind((dir / "a.txt").string() + ": ", 0), 0u) << "names the file first: " << over;
}

TEST_F(Files, RefusesWhatIsNotARegularFileAtOnce) {
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", dir / "zero_link");
  fs::create_directory(dir / "folder");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_NE(refusal(dir / "fifo").find("is a FIFO, not a regular file"), std::string::npos);
  EXPECT_NE(refusal("/dev/zero").find("is a character device"), std::string::npos);
  EXPECT_NE(refusal(dir / "zero_link").find("is a character device"), std::string::npos);
  EXPECT_NE(refusal(dir / "folder").find("is a directory"), std::string::npos);
  EXPECT_NE(refusal(dir / "missing").find("no such file"), std::string::npos);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0) << "no waiting on a FIFO";
}

TEST_F(Files, EscapesControlCharactersSoAMessageStaysOneLine) {
  EXPECT_EQ(escapeControl("a\nb\tc\x1b[31m\x7f"), "a\\nb\\tc\\x1b[31m\\x7f");
  EXPECT_EQ(escapeControl("caf\xc3\xa9 plain"), "caf\xc3\xa9 plain") << "UTF-8 passes";
  const std::string message = refusal(dir / "new\nline");
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST_F(Files, AnOutputReplacesTheOldFileOnlyWhenCommitted) {
  const fs::path path = dir / "out.bin";
  std::ofstream(path) << "old";
  {
    AtomicOutput out(path.string(), "the test output");
    out.write("new and longer", 14);
    EXPECT_EQ(contents(path), "old") << "not in place before commit";
  }
  EXPECT_EQ(contents(path), "old") << "dropped without commit: the old file stays";
  {
    AtomicOutput out(path.string(), "the test output");
    out.write("new and longer", 14);
    out.writeAt(0, "NEW", 3);
    out.commit();
  }
  EXPECT_EQ(contents(path), "NEW and longer");
  size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u) << "no temporary file left beside it";
}

TEST_F(Files, AnOutputThroughALinkKeepsTheLink) {
  std::ofstream(dir / "target.txt") << "old";
  fs::create_symlink(dir / "target.txt", dir / "link.txt");
  writeFileAtomically((dir / "link.txt").string(), "new", "the test output");
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(contents(dir / "target.txt"), "new");
}

TEST_F(Files, OutputPathsThatAreNotRegularFilesAreRefusedBeforeAnyWrite) {
  fs::create_directory(dir / "folder.json");
  fs::create_symlink("/dev/full", dir / "full.csv");
  ASSERT_EQ(::mkfifo((dir / "fifo.wav").c_str(), 0600), 0);
  const auto refused = [](const fs::path& path) {
    try {
      checkOutputPath(path.string(), "the test output");
    } catch (const OutputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused(dir / "folder.json").find("a directory, not a regular file"), std::string::npos);
  EXPECT_NE(refused(dir / "full.csv").find("a character device"), std::string::npos);
  EXPECT_NE(refused(dir / "fifo.wav").find("a FIFO"), std::string::npos);
  EXPECT_NE(refused(dir / "no" / "such.json").find("does not exist"), std::string::npos);
  EXPECT_EQ(refused(dir / "fresh.json"), "");
  EXPECT_THROW(AtomicOutput((dir / "folder.json").string(), "the test output"), OutputError);
}

// A full disk as the write sees it: the file size limit makes write() fail as ENOSPC would.
TEST_F(Files, AWriteErrorIsAnOutputErrorAndLeavesTheOldFile) {
  const fs::path path = dir / "out.bin";
  std::ofstream(path) << "old";
  struct rlimit before{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &before), 0);
  const auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = before;
  small.rlim_cur = 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    AtomicOutput out(path.string(), "the test output");
    const std::string block(4096, 'x');
    out.write(block.data(), block.size());
    out.commit();
  } catch (const OutputError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &before);
  std::signal(SIGXFSZ, oldHandler);
  EXPECT_NE(message.find("cannot write the test output: File too large"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_EQ(contents(path), "old");
}

}  // namespace
