// io.imu_csv through the one-stage harness: EuRoC's log with the defaults, column maps, units,
// comments and headers, exact timestamps, selection, and every error a user can cause.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <visionpipe/types.hpp>

#include "../stage_test_support.hpp"
#include "../stereo/stereo_test_data.hpp"

namespace {

using namespace vp_test;
using visionpipe::ImuSample;

std::string imu_yaml(const std::string& params) { return "stage: io.imu_csv\nparams: " + params + "\n"; }

// Runs the source to its end; returns the number of calls that emitted.
int run_all(visionpipe::testing::StageHarness& h, int limit = 100000) {
  int calls = 0;
  while (calls < limit && h.run_frame()) ++calls;
  return calls;
}

TEST(ImuCsv, ReadsEurocsLogWithTheDefaults) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path log = vp_stereo_test::euroc_micro_dir() / "mav0/imu0/data.csv";
  auto h = make_stage(imu_yaml("{file: \"" + log.string() + "\"}"), log.parent_path());
  EXPECT_EQ(run_all(h), 29120);  // every row of the file (its README: 29,120 rows)
  const auto& packets = h.outputs("imu");
  ASSERT_EQ(packets.size(), 29120u);
  // The first row, as written: 1403715273262142976,-0.0020943951023931952,0.017453292519943295,
  // 0.07749261878854824,9.0874956666666655,0.13075533333333333,-3.6938381666666662
  EXPECT_EQ(packets[0].timestamp_ns(), 1403715273262142976);
  const auto first = packets[0].as<ImuSample>();
  EXPECT_DOUBLE_EQ(first->angular_velocity[0], -0.0020943951023931952);
  EXPECT_DOUBLE_EQ(first->angular_velocity[2], 0.07749261878854824);
  EXPECT_DOUBLE_EQ(first->linear_acceleration[0], 9.0874956666666655);
  EXPECT_DOUBLE_EQ(first->linear_acceleration[2], -3.6938381666666662);
  EXPECT_EQ(first->frame, "imu0");
  EXPECT_EQ(first->roll, 0.0);
  // 200 Hz without gaps: every step within 4,999,936 .. 5,000,192 ns (README).
  for (size_t i = 1; i < packets.size(); ++i) {
    const std::int64_t dt = packets[i].timestamp_ns() - packets[i - 1].timestamp_ns();
    ASSERT_GE(dt, 4'999'936) << "row " << i;
    ASSERT_LE(dt, 5'000'192) << "row " << i;
  }
  h.close();
  EXPECT_EQ(h.metrics().values.at("imu_samples_count"), 29120);
}

TEST(ImuCsv, ColumnMapUnitsHeaderAndCommentsAreApplied) {
  ScratchDir dir;
  // Accel before gyro, seconds with nanosecond digits, degrees per second and g.
  write_text(dir / "imu.txt",
             "time gx? no: a free-form header line without '#'\n"
             "# t[s] ax ay az gx gy gz\n"
             "\n"
             "1403715273.262142976 0 0 1 90 0 -180\n"
             "   # an indented comment\n"
             "1403715273.267142912 0.5 0 -1 0 45 0\n");
  auto h = make_stage(imu_yaml("{file: imu.txt, columns: [0, 4, 5, 6, 1, 2, 3], timestamp_unit: s, "
                               "gyro_unit: deg/s, accel_unit: g, header_lines: 1, frame: adis}"),
                      dir.path());
  EXPECT_EQ(run_all(h), 2);
  const auto& packets = h.outputs("imu");
  ASSERT_EQ(packets.size(), 2u);
  EXPECT_EQ(packets[0].timestamp_ns(), 1403715273262142976);  // exact, where a double would be off
  EXPECT_EQ(packets[1].timestamp_ns(), 1403715273267142912);
  const auto a = packets[0].as<ImuSample>();
  EXPECT_NEAR(a->angular_velocity[0], M_PI / 2, 1e-12);
  EXPECT_NEAR(a->angular_velocity[2], -M_PI, 1e-12);
  EXPECT_NEAR(a->linear_acceleration[2], 9.80665, 1e-12);
  EXPECT_EQ(a->frame, "adis");
  const auto b = packets[1].as<ImuSample>();
  EXPECT_NEAR(b->angular_velocity[1], M_PI / 4, 1e-12);
  EXPECT_NEAR(b->linear_acceleration[0], 0.5 * 9.80665, 1e-12);
  EXPECT_NEAR(b->linear_acceleration[2], -9.80665, 1e-12);
}

TEST(ImuCsv, MillisecondsAndExponentsAreReadExactly) {
  ScratchDir dir;
  write_text(dir / "imu.csv", "1.5e3,0,0,0,0,0,9.81\n1500.0000015,0,0,0,0,0,9.81\n2000,0,0,0,0,0,9.81\n");
  auto h = make_stage(imu_yaml("{file: imu.csv, timestamp_unit: ms}"), dir.path());
  EXPECT_EQ(run_all(h), 3);
  const auto& packets = h.outputs("imu");
  EXPECT_EQ(packets[0].timestamp_ns(), 1'500'000'000);
  EXPECT_EQ(packets[1].timestamp_ns(), 1'500'000'002);  // 1.5 ns rounds away from zero
  EXPECT_EQ(packets[2].timestamp_ns(), 2'000'000'000);
}

TEST(ImuCsv, StartAndLimitSelectSamples) {
  ScratchDir dir;
  std::ostringstream rows;
  for (int i = 0; i < 10; ++i) rows << i * 5'000'000 << "," << i << ",0,0,0,0,9.81\n";
  write_text(dir / "imu.csv", rows.str());
  auto h = make_stage(imu_yaml("{file: imu.csv, start: 3, limit: 4}"), dir.path());
  EXPECT_EQ(run_all(h), 4);
  std::vector<double> gyro_x;
  for (const auto& s : h.outputs_as<ImuSample>("imu")) gyro_x.push_back(s->angular_velocity[0]);
  EXPECT_EQ(gyro_x, (std::vector<double>{3, 4, 5, 6}));
  EXPECT_EQ(h.outputs("imu")[0].timestamp_ns(), 15'000'000);
  h.close();
  EXPECT_EQ(h.metrics().values.at("imu_samples_count"), 4);
}

// Each bad file fails the replay at its row, naming file:line and what is wrong; the rows before it
// were emitted.
TEST(ImuCsv, BadRowsNameFileAndLine) {
  struct Case {
    const char* name;
    const char* second_row;
    const char* expected;
  };
  const Case cases[] = {
      {"word", "10,0,0,zero,0,0,9.81", "w_z 'zero' (column 3) is not a finite number"},
      {"nan", "10,0,0,0,nan,0,9.81", "a_x 'nan' (column 4) is not a finite number"},
      {"short", "10,0,0,0,0,0", "the row has 6 field(s), a_z is column 6"},
      {"timestamp", "1O,0,0,0,0,0,9.81", "timestamp '1O' (column 0) is not a number of ns"},
      {"repeat", "5,0,0,0,0,0,9.81", "timestamp 0.000000005 s repeats that of line 1"},
      {"backwards", "4,0,0,0,0,0,9.81", "timestamp 0.000000004 s is before that of line 1"},
      {"overflow", "99999999999999999999,0,0,0,0,0,9.81", "fits in 64-bit nanoseconds"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ScratchDir dir;
    write_text(dir / "imu.csv", std::string("5,0,0,0,0,0,9.81\n") + c.second_row + "\n");
    auto h = make_stage(imu_yaml("{file: imu.csv}"), dir.path());
    EXPECT_TRUE(h.run_frame());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find((dir / "imu.csv").string() + ":2: "), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_EQ(h.outputs("imu").size(), 1u);
  }
}

TEST(ImuCsv, MissingFileFailsAtOpenNamingIt) {
  ScratchDir dir;
  auto h = make_stage(imu_yaml("{file: absent.csv}"), dir.path());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("failed in open"), std::string::npos) << message;
  EXPECT_NE(message.find((dir / "absent.csv").string() + "' does not exist"), std::string::npos) << message;
}

TEST(ImuCsv, BadParametersAreRefusedNamingTheKey) {
  ScratchDir dir;
  write_text(dir / "imu.csv", "0,0,0,0,0,0,9.81\n");
  struct Case {
    const char* params;
    const char* expected;
  };
  const Case cases[] = {
      {"{columns: [0, 1, 2, 3, 4, 5]}", "columns"},
      {"{columns: [0, 1, 2, 3, 4, 5, 5]}", "must be distinct"},
      {"{columns: [0, 1, 2, 3, 4, 5, -6]}", "columns"},
      {"{timestamp_unit: minutes}", "timestamp_unit"},
      {"{gyro_unit: rpm}", "gyro_unit"},
      {"{limit: -1}", "limit"},
      {"{frame: \"\"}", "frame"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.params);
    std::string params = c.params;
    params.insert(1, "file: imu.csv, ");
    const std::string message = error_of([&] { make_stage(imu_yaml(params), dir.path()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
  EXPECT_NE(error_of([&] { make_stage(imu_yaml("{}"), dir.path()); }).find("file"), std::string::npos);
}

}  // namespace
