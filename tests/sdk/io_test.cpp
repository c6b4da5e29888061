// include/visionpipe/io.hpp: a failed atomic write names the file the user asked for; the
// temporary file beside it is only the detail.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "visionpipe/io.hpp"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

class AtomicWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vp-io-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// The error of a write that must fail.
visionpipe::Error failed_write(const fs::path& target) {
  try {
    visionpipe::write_file_atomically(target, "{}");
  } catch (const visionpipe::Error& e) {
    return e;
  }
  throw std::runtime_error("writing '" + target.string() + "' succeeded");
}

TEST_F(AtomicWrite, AFileThatCannotBeCreatedIsReportedAsTheTarget) {
  // 250 characters are a valid name; the temporary ".<name>.tmp<pid>-<n>" beside it is not.
  const fs::path target = dir_ / (std::string(250, 'a') + ".json");
  const visionpipe::Error e = failed_write(target);
  EXPECT_THAT(e.what(), HasSubstr("cannot write '" + target.string() + "'"));
  EXPECT_THAT(e.what(), Not(HasSubstr(".tmp")));
  EXPECT_THAT(e.detail(), HasSubstr(".tmp"));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(AtomicWrite, ATargetThatIsAFolderIsReportedAsTheTarget) {
  const fs::path target = dir_ / "out.json";
  fs::create_directories(target / "inside");
  const visionpipe::Error e = failed_write(target);
  EXPECT_THAT(e.what(), HasSubstr("cannot write '" + target.string() + "'"));
  EXPECT_THAT(e.what(), Not(HasSubstr(".tmp")));
  // Nothing left beside it.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(AtomicWrite, WritesTheFile) {
  visionpipe::write_file_atomically(dir_ / "a" / "b.txt", "hello");
  EXPECT_EQ(fs::file_size(dir_ / "a" / "b.txt"), 5u);
}

}  // namespace
