#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/io/atomic_file.hpp"
#include "testing/temp_dir.hpp"

namespace latent::io {
namespace {

using ::latent::testing::list_dir;
using ::latent::testing::message_of;
using ::latent::testing::read_bytes;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(AtomicFile, WritesAndRenames) {
  latent::testing::TempDir dir;
  write_atomically(dir / "out.json", [](std::ostream& os) { os << "{\"a\": 1}\n"; });
  EXPECT_EQ(read_bytes(dir / "out.json"), "{\"a\": 1}\n");
  EXPECT_THAT(list_dir(dir.path()), ElementsAre("out.json"));
}

TEST(AtomicFile, ReplacesAnExistingFileWhole) {
  latent::testing::TempDir dir;
  latent::testing::write_bytes(dir / "out.txt", "old content that is longer");
  write_atomically(dir / "out.txt", std::string_view("new"));
  EXPECT_EQ(read_bytes(dir / "out.txt"), "new");
  EXPECT_THAT(list_dir(dir.path()), ElementsAre("out.txt"));
}

TEST(AtomicFile, CallbackThrowingLeavesNothing) {
  latent::testing::TempDir dir;
  EXPECT_THROW(write_atomically(dir / "out.yaml",
                                [](std::ostream& os) {
                                  os << "partial: 1\n";
                                  throw std::runtime_error("estimation failed midway");
                                }),
               std::runtime_error);
  EXPECT_TRUE(list_dir(dir.path()).empty());
}

TEST(AtomicFile, CallbackThrowingKeepsThePreviousFile) {
  latent::testing::TempDir dir;
  latent::testing::write_bytes(dir / "out.yaml", "previous: 1\n");
  EXPECT_THROW(write_atomically(dir / "out.yaml", [](std::ostream&) { throw IoError("x"); }),
               IoError);
  EXPECT_EQ(read_bytes(dir / "out.yaml"), "previous: 1\n");
  EXPECT_THAT(list_dir(dir.path()), ElementsAre("out.yaml"));
}

TEST(AtomicFile, MissingDirectoryIsAnIoErrorNamingThePath) {
  latent::testing::TempDir dir;
  const auto target = dir / "no_such_dir" / "out.csv";
  const std::string msg =
      message_of<IoError>([&] { write_atomically(target, std::string_view("x")); });
  EXPECT_THAT(msg, HasSubstr(target.string()));
  EXPECT_THAT(msg, HasSubstr("directory"));
  EXPECT_TRUE(list_dir(dir.path()).empty());
}

TEST(AtomicFile, UncommittedObjectRemovesItsTemporary) {
  latent::testing::TempDir dir;
  {
    AtomicFile f(dir / "out.bin");
    f.write("abc");
    EXPECT_TRUE(std::filesystem::exists(f.temp_path()));
    EXPECT_EQ(f.temp_path().parent_path(), dir.path());  // same directory: atomic rename
    EXPECT_THAT(f.temp_path().filename().string(), HasSubstr("out.bin.tmp-"));
  }
  EXPECT_TRUE(list_dir(dir.path()).empty());
}

TEST(AtomicFile, TargetIsADirectoryFailsCleanly) {
  latent::testing::TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  EXPECT_THROW(write_atomically(dir / "sub", std::string_view("x")), IoError);
  EXPECT_THAT(list_dir(dir.path()), ElementsAre("sub"));
}

TEST(AtomicFile, EmptyPathIsInvalid) {
  EXPECT_THROW(AtomicFile(std::filesystem::path{}), InvalidArgument);
}

}  // namespace
}  // namespace latent::io
