#include "io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "core/error.hpp"
#include "temp_dir.hpp"

using namespace mpspd;
using mpspd::test::read_text;

TEST(AtomicFile, WritesContentAndLeavesNoTemporary) {
  test::TempDir dir;
  const auto path = dir.file("a.txt");
  io::write_file_atomic(path, [](std::ostream& out) { out << "hello\n"; });
  EXPECT_EQ(read_text(path), "hello\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  io::write_file_atomic(path, [](std::ostream& out) { out << "second"; });
  EXPECT_EQ(read_text(path), "second");
}

TEST(AtomicFile, WriterThatThrowsKeepsTheOldFile) {
  test::TempDir dir;
  const auto path = dir.file("keep.txt");
  io::write_file_atomic(path, [](std::ostream& out) { out << "good state"; });
  EXPECT_THROW(io::write_file_atomic(path,
                                     [](std::ostream& out) {
                                       out << "half of the new st";
                                       throw std::runtime_error("killed mid-write");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_text(path), "good state");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(AtomicFile, UnwritableFolderIsARunErrorNamingThePath) {
  test::TempDir dir;
  const auto path = dir.file("no/such/folder/x.bin");
  try {
    io::write_file_atomic(path, [](std::ostream& out) { out << "x"; });
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, FailedStreamIsARunError) {
  test::TempDir dir;
  const auto path = dir.file("bad.bin");
  io::write_file_atomic(path, [](std::ostream& out) { out << "old"; });
  // A stream that went bad (as on a full disk) must not replace the file.
  EXPECT_THROW(io::write_file_atomic(path, [](std::ostream& out) { out.setstate(std::ios::badbit); }), RunError);
  EXPECT_EQ(read_text(path), "old");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}
