// Whole-file input and output (core/io.hpp): the bytes round-trip, and every failure is an
// InputError that names the path.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FileIo, BytesRoundTripIncludingNulAndNoNewline) {
  test::TempDir dir("ff-io");
  const std::string bytes("a\0b\r\nc", 6);
  write_file(dir.path() / "x.bin", bytes);
  EXPECT_EQ(read_file(dir.path() / "x.bin"), bytes);
  write_file(dir.path() / "x.bin", "short");  // replaces, never appends
  EXPECT_EQ(read_file(dir.path() / "x.bin"), "short");
  write_file(dir.path() / "empty", "");
  EXPECT_EQ(read_file(dir.path() / "empty"), "");
}

TEST(FileIo, ErrorsNameThePathAndWhatIsWrong) {
  test::TempDir dir("ff-io");
  const fs::path missing = dir.path() / "missing.yaml";
  EXPECT_EQ(error_of([&] { (void)read_file(missing, "a job file"); }), missing.string() + ": no such file");
  EXPECT_EQ(error_of([&] { (void)read_file(dir.path(), "a job file"); }),
            dir.path().string() + ": is a directory, expected a job file");
  write_file(dir.path() / "e.stl", "");
  EXPECT_EQ(error_of([&] { require_regular_file(dir.path() / "e.stl", "a part file", false); }),
            (dir.path() / "e.stl").string() + ": the file is empty");
  EXPECT_EQ(error_of([&] { require_regular_file(dir.path() / "e.stl", "a part file"); }), "");
  const fs::path in_missing_dir = dir.path() / "no" / "such" / "dir" / "f.txt";
  EXPECT_EQ(error_of([&] { write_file(in_missing_dir, "x"); }), in_missing_dir.string() + ": cannot be opened for writing");
  EXPECT_EQ(error_of([&] { write_file(dir.path(), "x"); }), dir.path().string() + ": cannot be opened for writing");
  if (fs::exists("/dev/full")) {
    const std::string big(1 << 16, 'x');  // larger than the stream's buffer: the failure shows by close at the latest
    EXPECT_EQ(error_of([&] { write_file("/dev/full", big); }), "/dev/full: write failed");
  }
}

}  // namespace
}  // namespace fingerforge
