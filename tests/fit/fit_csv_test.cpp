// Reading the tidy results CSV: selection by scene and ray type, quoting, and errors that name
// the file, line and column.

#include "epobvh/fit/fit_csv.h"

#include <gtest/gtest.h>

#include <fstream>

#include "epobvh/core/error.h"
#include "test_support.h"

namespace epobvh {
namespace {

std::string write(const test::TempDir& dir, const std::string& text) {
  const std::string path = dir.file("results.csv");
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string error_of(const std::string& path, const std::string& scene = "room",
                     const std::string& rays = "diffuse") {
  try {
    read_fit_rows_csv(path, scene, rays);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(FitCsv, SelectsSceneAndRays) {
  test::TempDir dir;
  const std::string path = write(dir,
                                 "tree,scene,rays,sah,epo,m_mean,extra\r\n"
                                 "\"sweep, leaf 4\",room,diffuse,101.5,6.25,3.5,x\r\n"
                                 "binned,room,primary,99,6,3,x\r\n"
                                 "binned,\"room\",diffuse,  99 ,6e0,3.25,\"say \"\"hi\"\"\"\r\n"
                                 "binned,hall,diffuse,90,5,2,x\r\n"
                                 "\r\n");
  const std::vector<FitRow> rows = read_fit_rows_csv(path, "room", "diffuse");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].label, "sweep, leaf 4");
  EXPECT_EQ(rows[0].sah, 101.5);
  EXPECT_EQ(rows[0].epo, 6.25);
  EXPECT_EQ(rows[0].m, 3.5);
  EXPECT_EQ(rows[0].weight, 1);
  EXPECT_EQ(rows[1].label, "binned");
  EXPECT_EQ(rows[1].sah, 99);
  EXPECT_EQ(rows[1].m, 3.25);
}

TEST(FitCsv, EachSeedOfARayTypeIsItsOwnGroup) {
  test::TempDir dir;
  const std::string path = write(dir,
                                 "scene,rays,ray_seed,sah,epo,m_mean\n"
                                 "room,diffuse,1,10,2,30\nroom,diffuse,2,10,2,31\n"
                                 "room,diffuse,1,11,3,32\nroom,primary,1,11,3,33\n");
  const std::vector<FitGroup> groups = read_fit_groups_csv(path);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].ray_seed, "1");
  EXPECT_EQ(groups[0].rows.size(), 2u);
  EXPECT_EQ(groups[0].rows[1].m, 32);
  EXPECT_EQ(groups[1].ray_seed, "2");
  EXPECT_EQ(groups[2].rays, "primary");
  EXPECT_EQ(read_fit_rows_csv(path, "room", "diffuse", FitTarget::counts, {}, "2")[0].m, 31);
  EXPECT_EQ(read_fit_rows_csv(path, "room", "primary")[0].m, 33);
  EXPECT_NE(error_of(path).find("has 2 ray sets of rays 'diffuse' (ray_seed 1, 2): name one"),
            std::string::npos)
      << error_of(path);
}

TEST(FitCsv, WeightsAndLineLabels) {
  test::TempDir dir;
  const std::string path = write(dir, "scene,rays,sah,epo,m_mean,weight\nroom,diffuse,1,2,3,4\n");
  const std::vector<FitRow> rows = read_fit_rows_csv(path, "room", "diffuse");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].weight, 4);
  EXPECT_EQ(rows[0].label, path + ":2");
}

TEST(FitCsv, TheTimeTargetReadsTheTimingColumnInNanoseconds) {
  test::TempDir dir;
  const std::string path = write(dir,
                                 "scene,rays,sah,epo,m_mean,time_per_ray_1t_s\n"
                                 "room,diffuse,10,2,30,2.5e-7\nroom,diffuse,11,3,31,4e-7\n");
  const std::vector<FitRow> rows = read_fit_rows_csv(path, "room", "diffuse", FitTarget::time);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[0].m, 250);
  EXPECT_DOUBLE_EQ(rows[1].m, 400);
  EXPECT_EQ(rows[1].sah, 11);
  EXPECT_EQ(read_fit_rows_csv(path, "room", "diffuse")[1].m, 31);

  const std::string old = write(dir, "scene,rays,sah,epo,m_mean\nroom,diffuse,1,2,3\n");
  try {
    read_fit_rows_csv(old, "room", "diffuse", FitTarget::time);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":1: missing column 'time_per_ray_1t_s'"),
              std::string::npos)
        << e.what();
  }
}

TEST(FitCsv, MissingColumn) {
  test::TempDir dir;
  const std::string path = write(dir, "scene,rays,sah,m_mean\nroom,diffuse,1,3\n");
  const std::string message = error_of(path);
  EXPECT_NE(message.find(path + ":1: missing column 'epo'"), std::string::npos) << message;
}

TEST(FitCsv, BadNumberNamesLineAndColumn) {
  test::TempDir dir;
  const std::string path =
      write(dir, "scene,rays,sah,epo,m_mean\nroom,diffuse,1,2,3\nroom,diffuse,1,2x,3\n");
  const std::string message = error_of(path);
  EXPECT_NE(message.find(path + ":3, column 4 (epo): '2x' is not a finite number"),
            std::string::npos)
      << message;
  const std::string nan = write(dir, "scene,rays,sah,epo,m_mean\nroom,diffuse,1,2,nan\n");
  EXPECT_NE(error_of(nan).find(":2, column 5 (m_mean)"), std::string::npos);
}

TEST(FitCsv, WrongFieldCountAndBadQuotes) {
  test::TempDir dir;
  const std::string path = write(dir, "scene,rays,sah,epo,m_mean\nroom,diffuse,1,2\n");
  EXPECT_NE(error_of(path).find(path + ":2: 4 fields, the header has 5"), std::string::npos);
  const std::string open = write(dir, "scene,rays,sah,epo,m_mean\n\"room,diffuse,1,2,3\n");
  EXPECT_NE(error_of(open).find(":2, field 1: unterminated quoted field"), std::string::npos);
  const std::string after = write(dir, "scene,rays,sah,epo,m_mean\n\"room\"x,diffuse,1,2,3\n");
  EXPECT_NE(error_of(after).find(":2, field 1: text after the closing quote"), std::string::npos);
}

TEST(FitCsv, NoMatchingRowsListsWhatIsThere) {
  test::TempDir dir;
  const std::string path = write(dir, "scene,rays,sah,epo,m_mean\nhall,primary,1,2,3\n");
  const std::string message = error_of(path);
  EXPECT_NE(
      message.find("no row has scene 'room' and rays 'diffuse' (scenes: hall; rays: primary)"),
      std::string::npos)
      << message;
}

TEST(FitCsv, MissingAndEmptyFiles) {
  test::TempDir dir;
  EXPECT_NE(error_of(dir.file("absent.csv")).find("cannot open"), std::string::npos);
  EXPECT_NE(error_of(write(dir, "")).find("empty file"), std::string::npos);
  const std::string dup = write(dir, "scene,rays,sah,sah,epo,m_mean\n");
  EXPECT_NE(error_of(dup).find(":1, column 4: duplicate column name 'sah'"), std::string::npos);
}

}  // namespace
}  // namespace epobvh
