// imu.attitude on the real EuRoC V1_01 IMU (200 Hz, ADIS16448) against the vicon2gt ground truth
// (OpenVINS' re-estimate at the 20 Hz image stamps). The IMU is the body frame (imu0 T_BS = I) and
// the ground truth is the body pose in a gravity-aligned world, so the roll and pitch of both
// compare directly; yaw is not observable from gravity and is not compared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "../stage_test_support.hpp"

using visionpipe::ImuSample;
using visionpipe::Packet;
using vp_test::make_stage;
using vp_test::ScratchDir;

namespace {

namespace fs = std::filesystem;

fs::path euroc_folder() {
  const char* env = std::getenv("VISIONPIPE_DATA");
  const fs::path data = env && *env ? fs::path(env) : fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data";
  return data / "euroc-v1_01-micro";
}

// Comma-separated numbers per line, '#' lines skipped.
std::vector<std::vector<double>> read_rows(const fs::path& file, std::vector<std::int64_t>& stamps) {
  std::ifstream in(file);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream fields(line);
    std::string field;
    std::getline(fields, field, ',');
    stamps.push_back(std::stoll(field));
    std::vector<double> row;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(std::move(row));
  }
  return rows;
}

// Roll and pitch (Z-Y-X) of the Hamilton quaternion (w, x, y, z), body -> world.
std::pair<double, double> roll_pitch_of(double w, double x, double y, double z) {
  const double r20 = 2 * (x * z - w * y), r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
  return {std::atan2(r21, r22), std::asin(std::clamp(-r20, -1.0, 1.0))};
}

struct Errors {
  double max_roll_deg = 0, max_pitch_deg = 0, rms_roll_deg = 0, rms_pitch_deg = 0;
  size_t compared = 0;
};

Errors run_on_euroc(const std::string& params) {
  const fs::path folder = euroc_folder();
  std::vector<std::int64_t> imu_stamps, truth_stamps;
  const auto imu = read_rows(folder / "mav0" / "imu0" / "data.csv", imu_stamps);
  const auto truth = read_rows(folder / "gt_openvins" / "V1_01_easy.csv", truth_stamps);
  std::vector<std::int64_t> image_stamps;
  read_rows(folder / "mav0" / "cam0" / "data.csv", image_stamps);  // the triggers: one per image

  ScratchDir dir;
  auto h = make_stage("stage: imu.attitude\nparams: " + params + "\n", dir.path());
  size_t next_sample = 0, next_truth = 0;
  Errors e;
  for (const std::int64_t image : image_stamps) {
    while (next_sample < imu.size() && imu_stamps[next_sample] <= image) {
      const auto& row = imu[next_sample];
      ImuSample s;
      s.angular_velocity = {row[0], row[1], row[2]};
      s.linear_acceleration = {row[3], row[4], row[5]};
      s.frame = "imu0";
      h.push("imu", Packet::make(s, 0, imu_stamps[next_sample]));
      ++next_sample;
    }
    h.push("at", Packet::make(visionpipe::Metrics{}, 0, image));
    const size_t before = h.outputs("attitude").size();
    h.run_frame();
    if (h.outputs("attitude").size() == before) continue;  // still initialising
    // The ground-truth row of this image (within 256 ns: the csv's float rounding, README.txt).
    while (next_truth < truth.size() && truth_stamps[next_truth] < image - 1000) ++next_truth;
    if (next_truth == truth.size() || std::llabs(truth_stamps[next_truth] - image) > 1000) continue;
    const auto& q = truth[next_truth];
    const auto [roll, pitch] = roll_pitch_of(q[3], q[4], q[5], q[6]);
    const ImuSample& a = *h.outputs_as<ImuSample>("attitude").back();
    const double roll_error = std::remainder(a.roll - roll, 2 * M_PI) * 180 / M_PI;
    const double pitch_error = std::remainder(a.pitch - pitch, 2 * M_PI) * 180 / M_PI;
    e.max_roll_deg = std::max(e.max_roll_deg, std::abs(roll_error));
    e.max_pitch_deg = std::max(e.max_pitch_deg, std::abs(pitch_error));
    e.rms_roll_deg += roll_error * roll_error;
    e.rms_pitch_deg += pitch_error * pitch_error;
    ++e.compared;
  }
  h.close();
  if (e.compared > 0) {
    e.rms_roll_deg = std::sqrt(e.rms_roll_deg / static_cast<double>(e.compared));
    e.rms_pitch_deg = std::sqrt(e.rms_pitch_deg / static_cast<double>(e.compared));
  }
  return e;
}

}  // namespace

// Measured (94 images; the first is spent initialising from ten samples):
//   gyro bias unknown:               roll max 11.8 deg (rms 8.5), pitch max 1.35 deg (rms 1.15)
//   gyro bias of the ground truth:   roll max 1.41 deg (rms 1.04), pitch max 0.45 deg (rms 0.37)
// Why: the ADIS16448's gyro bias here is (-0.0022, 0.0215, 0.0770) rad/s (the vicon2gt estimate).
// Held off by the accelerometer, a bias b leaves a tilt error of about b * time_constant_s: 0.077
// rad = 4.4 deg with the default 1 s. The rig is pitched -68 deg (roll near 180), where a tilt error
// shows in roll magnified by 1 / cos(pitch) = 2.7: the 12 deg. Told the bias, what is left is the
// accelerometer's own bias, (-0.018, 0.066, 0.031) m/s^2: ~0.07 m/s^2 across gravity is 0.4 deg of
// tilt, 1.1 deg of roll at this pitch. The bounds below are those figures with ~10 % margin.
TEST(ImuAttitudeEuroc, RollAndPitchAgainstGroundTruth) {
  if (!fs::is_regular_file(euroc_folder() / "mav0" / "imu0" / "data.csv"))
    GTEST_SKIP() << "no EuRoC micro set at " << euroc_folder() << " (set VISIONPIPE_DATA)";
  const Errors raw = run_on_euroc("{}");
  std::cout << "gyro bias unknown: roll error max " << raw.max_roll_deg << " deg, rms " << raw.rms_roll_deg
            << " deg; pitch error max " << raw.max_pitch_deg << " deg, rms " << raw.rms_pitch_deg << " deg\n";
  EXPECT_EQ(raw.compared, 94u);
  EXPECT_LT(raw.max_roll_deg, 13.0);
  EXPECT_LT(raw.max_pitch_deg, 1.5);

  const Errors calibrated = run_on_euroc("{gyro_bias: [-0.00224703, 0.0215352, 0.0770299]}");
  std::cout << "gyro bias of the ground truth: roll error max " << calibrated.max_roll_deg << " deg, rms "
            << calibrated.rms_roll_deg << " deg; pitch error max " << calibrated.max_pitch_deg << " deg, rms "
            << calibrated.rms_pitch_deg << " deg\n";
  EXPECT_LT(calibrated.max_roll_deg, 1.6);
  EXPECT_LT(calibrated.max_pitch_deg, 0.5);
  EXPECT_LT(calibrated.rms_roll_deg, raw.rms_roll_deg / 5);
}
