// Internal to the core: the OpenContext and ProcessContext a stage is given, shared by the executor
// and the one-stage test harness (libvisionpipe_testing), so both enforce the same rules on what a
// stage may emit.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "visionpipe/core/registry.hpp"
#include "visionpipe/stage.hpp"

namespace visionpipe::core::internal {

// Logs through spdlog, prefixed with the node id.
void log_for_node(const std::string& node_id, const std::uint64_t* frame_index, LogLevel level,
                  std::string_view message);

class StageOpenContext final : public OpenContext {
 public:
  // `frames`: the pipeline's frame tree, outliving the context (null: none).
  // `registry`: answers packet_type() (null: no type is known).
  // `stop_flags`: polled by stop_requested(), as StageProcessContext's; null entries are ignored.
  StageOpenContext(std::string node_id, std::filesystem::path output_dir, const Contract& contract,
                   const FrameTree* frames = nullptr, const Registry* registry = nullptr,
                   std::vector<const std::atomic<bool>*> stop_flags = {})
      : node_id_(std::move(node_id)), output_dir_(std::move(output_dir)), contract_(&contract), frames_(frames),
        registry_(registry), stop_flags_(std::move(stop_flags)) {}
  bool stop_requested() const override;
  const std::string& node_id() const override { return node_id_; }
  const PacketTypeInfo* packet_type(std::string_view name) const override {
    return registry_ ? registry_->packet_type(name) : nullptr;
  }
  const FrameTree& frames() const override { return frames_ ? *frames_ : OpenContext::frames(); }
  const std::filesystem::path& output_dir() const override { return output_dir_; }
  void log(LogLevel level, std::string_view message) const override;
  void set_output_size(std::string_view port, size_t size) const override;

  // After open(): per contract output, the array size the stage set (nullopt: not an array, or
  // never set). Throws naming the first array output open() did not size.
  std::vector<std::optional<size_t>> output_sizes() const;

 private:
  std::string node_id_;
  std::filesystem::path output_dir_;
  const Contract* contract_;
  const FrameTree* frames_;
  const Registry* registry_;
  std::vector<const std::atomic<bool>*> stop_flags_;
  mutable std::vector<std::optional<size_t>> sizes_;  // open() gets a const context: it only reports
};

// One per node, reused for every frame: a stage never runs twice at once, so the executor points
// the same object at each frame's input packets and output slots in turn.
class StageProcessContext final : public ProcessContext {
 public:
  // `stop_flags` are polled by stop_requested(); null entries are ignored. `end_run_flag` is set
  // by end_run() (null: end_run() throws, as the SDK's default).
  StageProcessContext(std::string node_id, const Contract& contract,
                      std::vector<const std::atomic<bool>*> stop_flags,
                      std::atomic<bool>* end_run_flag = nullptr);

  // Index of a port in the contract, -1 when the contract has no such port.
  int input_index(std::string_view port) const;
  int output_index(std::string_view port) const;

  // Where each contract output's packets go in the `outputs` given to begin_frame: output k has
  // counts[k] slots, after those of the outputs before it; element e of an array output goes to
  // its e-th slot when e < counts[k] (elements nobody reads are not kept). sizes[k]: an array
  // output's size from open(), which emit_at() checks. By default every output has one slot and
  // arrays none.
  void set_output_layout(std::vector<size_t> counts, std::vector<std::optional<size_t>> sizes);
  size_t output_slot_count() const { return slot_count_; }
  size_t output_first_slot(size_t output) const { return first_[output]; }
  size_t output_slots(size_t output) const { return count_[output]; }
  size_t output_array_size(size_t output) const { return sizes_[output].value_or(0); }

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
  void emit_at(std::string_view port, size_t index, Packet packet) override;
  void set_timestamp_ns(std::int64_t timestamp_ns) override;
  void end_of_stream() override;
  bool stop_requested() const override;
  void end_run() override;
  void log(LogLevel level, std::string_view message) const override;

 private:
  std::string declared_outputs() const;
  // The contract output `port`, checked: declared, an array or not as `array` says, the packet's
  // type. Its index.
  size_t checked_output(std::string_view port, bool array, const Packet& packet) const;
  void put_in_slot(size_t slot, std::string_view port, Packet packet);

  std::string node_id_;
  const Contract* contract_;
  std::vector<const std::atomic<bool>*> stop_flags_;
  std::atomic<bool>* end_run_flag_ = nullptr;
  std::uint64_t frame_index_ = 0;
  std::int64_t timestamp_ns_ = 0;
  int checked_input_index(std::string_view port) const;

  const std::span<const Packet>* inputs_ = nullptr;
  Packet* outputs_ = nullptr;
  bool ended_stream_ = false;
  std::vector<size_t> first_, count_;
  std::vector<std::optional<size_t>> sizes_;
  size_t slot_count_ = 0;
};

}  // namespace visionpipe::core::internal
