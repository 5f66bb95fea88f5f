#include "io/csv_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "temp_dir.hpp"

using mpspd::io::CsvWriter;
using mpspd::test::read_text;
using mpspd::test::write_text;

TEST(CsvWriter, HeaderAndFullPrecisionRows) {
  mpspd::test::TempDir dir;
  const auto path = dir.file("probes.csv");
  CsvWriter w;
  w.open(path, {"time", "p1", "gauge"});
  w.row({0.0, 1.0 / 3.0, -2.5e-7});
  // Flushed per row: readable before close.
  EXPECT_EQ(read_text(path), "time,p1,gauge\n0,0.3333333333333333,-2.5e-07\n");
  w.row({0.1, 2, 3});
  w.close();
  EXPECT_EQ(read_text(path), "time,p1,gauge\n0,0.3333333333333333,-2.5e-07\n0.1,2,3\n");
  EXPECT_FALSE(w.is_open());
}

TEST(CsvWriter, RowOfWrongWidthIsRejected) {
  mpspd::test::TempDir dir;
  CsvWriter w;
  w.open(dir.file("e.csv"), {"time", "a"});
  EXPECT_THROW(w.row({1.0}), std::logic_error);
}

TEST(CsvWriter, WithoutAppendStartsAfresh) {
  mpspd::test::TempDir dir;
  const auto path = dir.file("e.csv");
  write_text(path, "time,a\n0,1\n1,2\n");
  CsvWriter w;
  w.open(path, {"time", "a"});
  w.close();
  EXPECT_EQ(read_text(path), "time,a\n");
}

TEST(CsvWriter, AppendKeepsRowsUpToRestartTimeAndDropsTheRest) {
  mpspd::test::TempDir dir;
  const auto path = dir.file("energy.csv");
  {
    CsvWriter w;
    w.open(path, {"time", "e"});
    for (int k = 0; k <= 5; ++k) w.row({0.1 * k, double(k)});
  }
  // A checkpoint taken at t = 0.2 (0.1 * 2 in floating point) and a run killed later.
  CsvWriter w;
  w.open(path, {"time", "e"}, true, 0.1 * 2);
  w.row({0.1 * 3, 30});
  w.close();
  EXPECT_EQ(read_text(path), "time,e\n0,0\n0.1,1\n0.2,2\n0.30000000000000004,30\n");
}

TEST(CsvWriter, AppendDropsAnIncompleteLastLine) {
  mpspd::test::TempDir dir;
  const auto path = dir.file("p.csv");
  write_text(path, "time,a\n0,1\n0.5,2\n0.7,3");  // killed while writing the last row
  CsvWriter w;
  w.open(path, {"time", "a"}, true, 10.0);
  w.close();
  EXPECT_EQ(read_text(path), "time,a\n0,1\n0.5,2\n");
}

TEST(CsvWriter, AppendToMissingFileCreatesIt) {
  mpspd::test::TempDir dir;
  const auto path = dir.file("new.csv");
  CsvWriter w;
  w.open(path, {"time"}, true, 1.0);
  w.row({2.0});
  w.close();
  EXPECT_EQ(read_text(path), "time\n2\n");
}

TEST(CsvWriter, AppendWithOtherColumnsMovesTheOldFileAside) {
  mpspd::test::TempDir dir;
  const auto path = dir.file("p.csv");
  write_text(path, "time,old\n0,1\n");
  CsvWriter w;
  w.open(path, {"time", "new"}, true, 1.0);
  w.close();
  EXPECT_EQ(read_text(path), "time,new\n");
  EXPECT_EQ(read_text(path + ".before-restart"), "time,old\n0,1\n");
}
