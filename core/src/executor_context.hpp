// Internal to the core: the OpenContext and ProcessContext a stage is given, shared by the executor
// and the one-stage test harness (libvisionpipe_testing), so both enforce the same rules on what a
// stage may emit.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "visionpipe/stage.hpp"

namespace visionpipe::core::internal {

// Logs through spdlog, prefixed with the node id.
void log_for_node(const std::string& node_id, const std::uint64_t* frame_index, LogLevel level,
                  std::string_view message);

class StageOpenContext final : public OpenContext {
 public:
  StageOpenContext(std::string node_id, std::filesystem::path output_dir)
      : node_id_(std::move(node_id)), output_dir_(std::move(output_dir)) {}
  const std::string& node_id() const override { return node_id_; }
  const std::filesystem::path& output_dir() const override { return output_dir_; }
  void log(LogLevel level, std::string_view message) const override;

 private:
  std::string node_id_;
  std::filesystem::path output_dir_;
};

// One per node, reused for every frame: a stage never runs twice at once, so the executor points
// the same object at each frame's input packets and output slots in turn.
class StageProcessContext final : public ProcessContext {
 public:
  // `stop_flags` are polled by stop_requested(); null entries are ignored.
  StageProcessContext(std::string node_id, const Contract& contract,
                      std::vector<const std::atomic<bool>*> stop_flags);

  // Index of a port in the contract, -1 when the contract has no such port.
  int input_index(std::string_view port) const;
  int output_index(std::string_view port) const;

  // Point the context at one call. inputs[i] holds contract input i's packets for the call (none
  // when absent; a `between` input's batch; an array input's packets, one per connection, empty
  // where absent); outputs has one empty slot per contract output and receives what the stage
  // emits.
  void begin_frame(std::uint64_t frame_index, std::int64_t timestamp_ns,
                   const std::span<const Packet>* inputs, Packet* outputs);
  // After process() returned: stamps every emitted packet with the frame index and the frame's
  // final timestamp (a source may set it after emitting), or drops them when the stage ended its
  // stream. Returns whether any packet is left on an output.
  bool finish_frame();
  // After process() threw: drops what it emitted, so nothing half-made travels on.
  void abandon_frame();
  bool ended_stream() const { return ended_stream_; }

  // ProcessContext
  std::uint64_t frame_index() const override { return frame_index_; }
  std::int64_t timestamp_ns() const override { return timestamp_ns_; }
  const Packet* input(std::string_view port) const override;
  std::span<const Packet> packets(std::string_view port) const override;
  void emit(std::string_view port, Packet packet) override;
  void set_timestamp_ns(std::int64_t timestamp_ns) override;
  void end_of_stream() override;
  bool stop_requested() const override;
  void log(LogLevel level, std::string_view message) const override;

 private:
  std::string declared_outputs() const;

  std::string node_id_;
  const Contract* contract_;
  std::vector<const std::atomic<bool>*> stop_flags_;
  std::uint64_t frame_index_ = 0;
  std::int64_t timestamp_ns_ = 0;
  int checked_input_index(std::string_view port) const;

  const std::span<const Packet>* inputs_ = nullptr;
  Packet* outputs_ = nullptr;
  bool ended_stream_ = false;
};

}  // namespace visionpipe::core::internal
