#include "executor_trace.hpp"

#include <cerrno>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include "visionpipe/error.hpp"
#include "visionpipe/io.hpp"

namespace visionpipe::core::internal {

namespace {
std::atomic<std::uint64_t> g_trace_generation{0};

// Each thread gets a small index per writer (tid in the trace), assigned on its first event.
struct ThreadTraceIndex {
  std::uint64_t generation = 0;
  int index = 0;
};
thread_local ThreadTraceIndex t_trace_index;
}  // namespace

TraceWriter::TraceWriter(std::filesystem::path target, Clock::time_point origin,
                         std::string process_name)
    : target_(std::move(target)), origin_(origin), generation_(++g_trace_generation) {
  std::error_code ec;
  if (target_.has_parent_path()) std::filesystem::create_directories(target_.parent_path(), ec);
  if (ec)
    VP_THROW("cannot create the folder of trace file '" << target_.string() << "': " << ec.message());
  temporary_ = temporary_path_for(target_);
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    const int error = errno;
    throw_write_error(target_, "cannot create a file in its folder (" + std::generic_category().message(error) + ")",
                      temporary_, __FILE__, __LINE__);
  }
  const nlohmann::json name_event = {{"name", "process_name"}, {"ph", "M"}, {"pid", 1}, {"tid", 0},
                                     {"args", {{"name", process_name}}}};
  out_ << "{\"displayTimeUnit\":\"ms\",\"traceEvents\":[\n"
       << name_event.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  first_event_ = false;
}

TraceWriter::~TraceWriter() {
  if (finished_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(temporary_, ec);
}

int TraceWriter::thread_index() {
  if (t_trace_index.generation != generation_) {
    t_trace_index.generation = generation_;
    t_trace_index.index = next_thread_index_++;
  }
  return t_trace_index.index;
}

void TraceWriter::complete_event(const std::string& node_id, const std::string& stage,
                                 Clock::time_point start, Clock::time_point end,
                                 std::optional<std::uint64_t> frame, const char* phase) {
  using std::chrono::duration;
  const double ts_us = duration<double, std::micro>(start - origin_).count();
  const double dur_us = duration<double, std::micro>(end - start).count();
  nlohmann::json event = {{"name", node_id}, {"cat", stage}, {"ph", "X"}, {"ts", ts_us},
                          {"dur", dur_us},   {"pid", 1},     {"tid", thread_index()}};
  nlohmann::json args = nlohmann::json::object();
  if (frame) args["frame"] = *frame;
  if (phase) args["phase"] = phase;
  event["args"] = std::move(args);
  // Node ids come from the user's YAML: bad UTF-8 is replaced rather than failing the run.
  const std::string text = event.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::lock_guard lock(mutex_);
  out_ << (first_event_ ? "" : ",\n") << text;
  first_event_ = false;
}

void TraceWriter::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  // Name the thread rows so Perfetto shows "worker 1", "worker 2", ... instead of bare numbers.
  for (int tid = 1; tid < next_thread_index_.load(); ++tid) {
    const nlohmann::json name_event = {{"name", "thread_name"}, {"ph", "M"}, {"pid", 1}, {"tid", tid},
                                       {"args", {{"name", "worker " + std::to_string(tid)}}}};
    out_ << ",\n" << name_event.dump();
  }
  out_ << "\n]}\n";
  out_.flush();
  const bool good = static_cast<bool>(out_);
  out_.close();
  finished_ = true;
  if (!good) {
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
    VP_THROW("cannot write trace file '" << target_.string() << "' (disk full?)");
  }
  commit_file(temporary_, target_);
}

}  // namespace visionpipe::core::internal
