// Helpers of the recorded-data source tests (io.euroc, io.pose_csv, io.stamped_images): running a
// timed source to its end, the timestamps it emitted, and EuRoC's data.csv timestamps read
// independently of the stages.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <visionpipe/packet.hpp>
#include <visionpipe/testing/harness.hpp>

namespace vp_test {

// Calls the stage until it ends its stream; the number of calls that emitted.
inline int run_all(visionpipe::testing::StageHarness& h) {
  int calls = 0;
  while (h.run_frame()) ++calls;
  return calls;
}

inline std::vector<std::int64_t> stamps_of(const std::vector<visionpipe::Packet>& packets) {
  std::vector<std::int64_t> stamps;
  for (const auto& p : packets) stamps.push_back(p.timestamp_ns());
  return stamps;
}

// The first column of a EuRoC data.csv.
inline std::vector<std::int64_t> csv_timestamps(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::int64_t> stamps;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') stamps.push_back(std::stoll(line.substr(0, line.find(','))));
  return stamps;
}

}  // namespace vp_test
