#include "latest_jpeg.hpp"

#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace visionpipe::view {

void LatestJpeg::publish(const cv::Mat& bgr, std::uint64_t frame_index) {
  cv::Mat copy = bgr.clone();  // outside the lock: clients are never kept waiting by the copy
  std::lock_guard lock(mutex_);
  frame_ = std::move(copy);
  frame_index_ = frame_index;
  ++sequence_;
  published_.notify_all();
}

LatestJpeg::Snapshot LatestJpeg::encoded(std::unique_lock<std::mutex>& lock) {
  if (sequence_ == 0) return {};
  if (jpeg_sequence_ == sequence_) return {jpeg_sequence_, jpeg_frame_index_, jpeg_};
  const cv::Mat frame = frame_;  // shares the pixels: publish() replaces, never writes into them
  const std::uint64_t sequence = sequence_, frame_index = frame_index_;
  lock.unlock();
  std::lock_guard encoding(encode_mutex_);
  lock.lock();
  if (jpeg_sequence_ >= sequence) return {jpeg_sequence_, jpeg_frame_index_, jpeg_};  // another client did it
  lock.unlock();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<uchar> bytes;
  cv::imencode(".jpg", frame, bytes, {cv::IMWRITE_JPEG_QUALITY, quality_});
  auto jpeg = std::make_shared<const std::string>(bytes.begin(), bytes.end());
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  lock.lock();
  ++encoded_count_;
  encode_ms_total_ += ms;
  if (sequence > jpeg_sequence_) {
    jpeg_ = jpeg;
    jpeg_sequence_ = sequence;
    jpeg_frame_index_ = frame_index;
  }
  return {sequence, frame_index, std::move(jpeg)};
}

LatestJpeg::Snapshot LatestJpeg::latest() {
  std::unique_lock lock(mutex_);
  return encoded(lock);
}

LatestJpeg::Snapshot LatestJpeg::wait_newer(std::uint64_t after, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!published_.wait_for(lock, timeout, [&] { return closed_ || sequence_ > after; }) || closed_) return {};
  return encoded(lock);
}

void LatestJpeg::close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  published_.notify_all();
}

bool LatestJpeg::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

std::uint64_t LatestJpeg::encoded_count() const {
  std::lock_guard lock(mutex_);
  return encoded_count_;
}

double LatestJpeg::encode_ms_total() const {
  std::lock_guard lock(mutex_);
  return encode_ms_total_;
}

}  // namespace visionpipe::view
