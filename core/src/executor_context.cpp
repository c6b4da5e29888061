#include "executor_context.hpp"

#include <algorithm>
#include <sstream>
#include <utility>

#include <spdlog/spdlog.h>

namespace visionpipe::core::internal {

void log_for_node(const std::string& node_id, const std::uint64_t* frame_index, LogLevel level,
                  std::string_view message) {
  const auto spd_level = level == LogLevel::kDebug     ? spdlog::level::debug
                         : level == LogLevel::kWarning ? spdlog::level::warn
                                                       : spdlog::level::info;
  if (frame_index)
    spdlog::log(spd_level, "[{}] frame {}: {}", node_id, *frame_index, message);
  else
    spdlog::log(spd_level, "[{}] {}", node_id, message);
}

void StageOpenContext::log(LogLevel level, std::string_view message) const {
  log_for_node(node_id_, nullptr, level, message);
}

void StageOpenContext::set_output_size(std::string_view port, size_t size) const {
  const auto& outputs = contract_->outputs;
  const auto it = std::find_if(outputs.begin(), outputs.end(), [&](const PortSpec& p) { return p.name == port; });
  if (it == outputs.end())
    VP_THROW("node '" << node_id_ << "' set the size of output '" << port << "', which its contract does not declare");
  if (!it->array)
    VP_THROW("node '" << node_id_ << "' set the size of output '" << port << "', which is not an array");
  sizes_.resize(outputs.size());
  sizes_[static_cast<size_t>(it - outputs.begin())] = size;
}

std::vector<std::optional<size_t>> StageOpenContext::output_sizes() const {
  std::vector<std::optional<size_t>> sizes = sizes_;
  sizes.resize(contract_->outputs.size());
  for (size_t k = 0; k < sizes.size(); ++k)
    if (contract_->outputs[k].array && !sizes[k])
      VP_THROW("node '" << node_id_ << "' did not say how many elements its array output '"
                        << contract_->outputs[k].name << "' has (open() must call set_output_size)");
  return sizes;
}

StageProcessContext::StageProcessContext(std::string node_id, const Contract& contract,
                                         std::vector<const std::atomic<bool>*> stop_flags,
                                         std::atomic<bool>* end_run_flag)
    : node_id_(std::move(node_id)), contract_(&contract), stop_flags_(std::move(stop_flags)),
      end_run_flag_(end_run_flag) {
  std::vector<size_t> counts;
  for (const PortSpec& p : contract.outputs) counts.push_back(p.array ? 0 : 1);
  set_output_layout(std::move(counts), std::vector<std::optional<size_t>>(contract.outputs.size()));
}

void StageProcessContext::set_output_layout(std::vector<size_t> counts, std::vector<std::optional<size_t>> sizes) {
  count_ = std::move(counts);
  sizes_ = std::move(sizes);
  first_.clear();
  slot_count_ = 0;
  for (size_t count : count_) {
    first_.push_back(slot_count_);
    slot_count_ += count;
  }
}

int StageProcessContext::input_index(std::string_view port) const {
  for (size_t i = 0; i < contract_->inputs.size(); ++i)
    if (contract_->inputs[i].name == port) return static_cast<int>(i);
  return -1;
}

int StageProcessContext::output_index(std::string_view port) const {
  for (size_t i = 0; i < contract_->outputs.size(); ++i)
    if (contract_->outputs[i].name == port) return static_cast<int>(i);
  return -1;
}

void StageProcessContext::begin_frame(std::uint64_t frame_index, std::int64_t timestamp_ns,
                                      const std::span<const Packet>* inputs, Packet* outputs) {
  frame_index_ = frame_index;
  timestamp_ns_ = timestamp_ns;
  inputs_ = inputs;
  outputs_ = outputs;
  ended_stream_ = false;
}

bool StageProcessContext::finish_frame() {
  bool any = false;
  for (size_t i = 0; i < slot_count_; ++i) {
    Packet& slot = outputs_[i];
    if (slot.empty()) continue;
    if (ended_stream_) {
      slot = Packet{};
      continue;
    }
    slot = slot.with_frame(frame_index_, timestamp_ns_);
    any = true;
  }
  return any;
}

void StageProcessContext::abandon_frame() {
  for (size_t i = 0; i < slot_count_; ++i) outputs_[i] = Packet{};
}

int StageProcessContext::checked_input_index(std::string_view port) const {
  const int i = input_index(port);
  if (i < 0) {
    std::ostringstream names;
    for (size_t k = 0; k < contract_->inputs.size(); ++k)
      names << (k ? ", " : "") << contract_->inputs[k].name;
    VP_THROW("node '" << node_id_ << "' asked for input port '" << port
                      << "', which its contract does not declare (inputs: "
                      << (contract_->inputs.empty() ? "none" : names.str()) << ")");
  }
  return i;
}

const Packet* StageProcessContext::input(std::string_view port) const {
  const int i = checked_input_index(port);
  if (!inputs_) return nullptr;
  const std::span<const Packet> packets = inputs_[i];
  if (packets.empty()) return nullptr;
  const PortSpec& spec = contract_->inputs[static_cast<size_t>(i)];
  // A batch's newest; an array's first connection.
  const Packet& p = spec.policy.kind == InputPolicy::Kind::kBetween && !spec.array ? packets.back() : packets.front();
  return p.empty() ? nullptr : &p;
}

std::span<const Packet> StageProcessContext::packets(std::string_view port) const {
  const int i = checked_input_index(port);
  return inputs_ ? inputs_[i] : std::span<const Packet>{};
}

std::string StageProcessContext::declared_outputs() const {
  if (contract_->outputs.empty()) return "none";
  std::ostringstream names;
  for (size_t k = 0; k < contract_->outputs.size(); ++k)
    names << (k ? ", " : "") << contract_->outputs[k].name << " (" << contract_->outputs[k].type << ")";
  return names.str();
}

size_t StageProcessContext::checked_output(std::string_view port, bool array, const Packet& packet) const {
  const int i = output_index(port);
  if (i < 0)
    VP_THROW("node '" << node_id_ << "' emitted on output port '" << port
                      << "', which its contract does not declare (outputs: " << declared_outputs()
                      << ")");
  const PortSpec& spec = contract_->outputs[static_cast<size_t>(i)];
  if (spec.array != array)
    VP_THROW("node '" << node_id_ << "' emitted on output port '" << port << "' with "
                      << (array ? "emit_at(), but the port is not an array: use emit()"
                                : "emit(), but the port is an array: use emit_at(port, element, packet)"));
  if (packet.empty())
    VP_THROW("node '" << node_id_ << "' emitted an empty packet on output port '" << port << "'");
  // Connections were type-checked against the contract; a packet of another type would reach a
  // consumer that cannot read it.
  if (spec.type != kAnyPacketType && packet.type() != spec.type)
    VP_THROW("node '" << node_id_ << "' emitted a '" << packet.type() << "' packet on output port '"
                      << port << "', which is declared as '" << spec.type << "'");
  return static_cast<size_t>(i);
}

void StageProcessContext::put_in_slot(size_t slot, std::string_view port, Packet packet) {
  Packet& target = outputs_[slot];
  if (!target.empty())
    VP_THROW("node '" << node_id_ << "' emitted twice on output port '" << port << "' in frame "
                      << frame_index_ << "; a port carries one packet per frame");
  target = std::move(packet);
}

void StageProcessContext::emit(std::string_view port, Packet packet) {
  const size_t k = checked_output(port, false, packet);
  put_in_slot(first_[k], port, std::move(packet));
}

void StageProcessContext::emit_at(std::string_view port, size_t index, Packet packet) {
  const size_t k = checked_output(port, true, packet);
  if (!sizes_[k])
    VP_THROW("node '" << node_id_ << "' emitted on array output '" << port
                      << "' before saying its size (open() must call set_output_size)");
  if (index >= *sizes_[k])
    VP_THROW("node '" << node_id_ << "' emitted on element " << index << " of output '" << port << "', which has "
                      << *sizes_[k] << " element" << (*sizes_[k] == 1 ? "" : "s") << " (set in open())");
  if (index >= count_[k]) return;  // nobody reads this element
  const std::string element = std::string(port) + "." + std::to_string(index);
  put_in_slot(first_[k] + index, element, std::move(packet));
}

void StageProcessContext::set_timestamp_ns(std::int64_t timestamp_ns) {
  if (!contract_->is_source())
    VP_THROW("node '" << node_id_
                      << "' called set_timestamp_ns(), which only sources may call: a frame's "
                         "timestamp comes from its source");
  timestamp_ns_ = timestamp_ns;
}

void StageProcessContext::end_of_stream() {
  if (!contract_->is_source())
    VP_THROW("node '" << node_id_
                      << "' called end_of_stream(), which only sources (stages without inputs) may "
                         "call");
  ended_stream_ = true;
}

namespace {

bool any_set(const std::vector<const std::atomic<bool>*>& flags) {
  for (const auto* flag : flags)
    if (flag && flag->load(std::memory_order_relaxed)) return true;
  return false;
}

}  // namespace

bool StageOpenContext::stop_requested() const { return any_set(stop_flags_); }

bool StageProcessContext::stop_requested() const { return any_set(stop_flags_); }

void StageProcessContext::end_run() {
  if (!end_run_flag_) ProcessContext::end_run();
  if (!end_run_flag_->exchange(true, std::memory_order_acq_rel))
    log_for_node(node_id_, &frame_index_, LogLevel::kInfo,
                 "ends the run: no new frames start, the frames in flight are finished");
}

void StageProcessContext::log(LogLevel level, std::string_view message) const {
  log_for_node(node_id_, &frame_index_, level, message);
}

}  // namespace visionpipe::core::internal
