// The latest composed frame of view.web, JPEG-encoded on demand for the HTTP clients. The
// pipeline's thread only copies the frame in (publish); a client that wants it encodes it, once
// per frame whatever the number of clients. Latest frame wins: a client too slow for the stream
// gets the newest frame when it is ready again, and the frames in between are never queued.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include <opencv2/core.hpp>

namespace visionpipe::view {

class LatestJpeg {
 public:
  struct Snapshot {
    std::uint64_t sequence = 0;  // 0: no frame yet; then 1, 2, ... per published frame
    std::uint64_t frame_index = 0;
    std::shared_ptr<const std::string> jpeg;  // null when sequence is 0
  };

  explicit LatestJpeg(int quality) : quality_(quality) {}

  void publish(const cv::Mat& bgr, std::uint64_t frame_index);
  // The newest frame.
  Snapshot latest();
  // The newest frame once it is newer than `after`; nullopt-like (sequence 0) after `timeout` or
  // once closed.
  Snapshot wait_newer(std::uint64_t after, std::chrono::milliseconds timeout);
  void close();
  bool closed() const;

  std::uint64_t encoded_count() const;
  double encode_ms_total() const;

 private:
  Snapshot encoded(std::unique_lock<std::mutex>& lock);

  const int quality_;
  mutable std::mutex mutex_;
  std::condition_variable published_;
  cv::Mat frame_;
  std::uint64_t sequence_ = 0, frame_index_ = 0;
  std::shared_ptr<const std::string> jpeg_;  // of `jpeg_sequence_`
  std::uint64_t jpeg_sequence_ = 0, jpeg_frame_index_ = 0;
  bool closed_ = false;
  std::mutex encode_mutex_;  // one encoder at a time: others wait for its result
  std::uint64_t encoded_count_ = 0;
  double encode_ms_total_ = 0;
};

}  // namespace visionpipe::view
