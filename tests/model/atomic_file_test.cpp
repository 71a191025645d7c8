#include "pneumo/model/atomic_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace pneumo::model {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("pneumo_atomic_file_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string PathOf(const std::string& file) const { return (dir_ / file).string(); }
  int FileCount() const {
    int n = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir_)) ++n;
    return n;
  }

  std::filesystem::path dir_;
};

TEST_F(AtomicFile, WritesTheContentsAndLeavesNoTemporaryFile) {
  const std::string path = PathOf("out.json");
  WriteFileAtomically(path, "{\"a\": 1}\n");
  EXPECT_EQ(ReadWholeFile(path), "{\"a\": 1}\n");
  EXPECT_EQ(FileCount(), 1);
}

TEST_F(AtomicFile, ReplacesAnExistingFile) {
  const std::string path = PathOf("out.txt");
  WriteFileAtomically(path, "old contents, rather long\n");
  WriteFileAtomically(path, "new\n");
  EXPECT_EQ(ReadWholeFile(path), "new\n");
  EXPECT_EQ(FileCount(), 1);
}

TEST_F(AtomicFile, KeepsBinaryContentsExactly) {
  std::string contents(200000, '\0');
  for (std::size_t i = 0; i < contents.size(); ++i) contents[i] = static_cast<char>(i * 7919 % 256);
  const std::string path = PathOf("blob.bin");
  WriteFileAtomically(path, contents);
  EXPECT_EQ(ReadWholeFile(path), contents);
  WriteFileAtomically(path, "");
  EXPECT_EQ(ReadWholeFile(path), "");
}

TEST_F(AtomicFile, NamesThePathWhenTheDirectoryDoesNotExist) {
  const std::string path = PathOf("no/such/dir/out.json");
  EXPECT_THAT([&] { WriteFileAtomically(path, "x"); },
              ThrowsMessage<std::runtime_error>(HasSubstr(path)));
  EXPECT_EQ(FileCount(), 0);
}

TEST_F(AtomicFile, FailedWriteLeavesTheExistingTargetIntactAndNoTemporaryFile) {
  // Renaming a file over a non-empty directory fails after the temporary file is written.
  const std::string path = PathOf("target");
  std::filesystem::create_directories(path);
  std::ofstream(PathOf("target/inside.txt")) << "precious";
  EXPECT_THAT([&] { WriteFileAtomically(path, "replacement"); },
              ThrowsMessage<std::runtime_error>(HasSubstr(path)));
  EXPECT_TRUE(std::filesystem::is_directory(path));
  EXPECT_EQ(ReadWholeFile(PathOf("target/inside.txt")), "precious");
  EXPECT_EQ(FileCount(), 1);
}

TEST_F(AtomicFile, ReadWholeFileNamesAMissingFile) {
  const std::string path = PathOf("absent.txt");
  EXPECT_THAT([&] { ReadWholeFile(path); }, ThrowsMessage<std::runtime_error>(HasSubstr(path)));
}

TEST_F(AtomicFile, ReadWholeFileRejectsADirectory) {
  EXPECT_THAT([&] { ReadWholeFile(dir_.string()); },
              ThrowsMessage<std::runtime_error>(HasSubstr(dir_.string())));
}

}  // namespace
}  // namespace pneumo::model
