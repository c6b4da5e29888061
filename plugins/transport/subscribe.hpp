// transport.subscribe — the packets another process's transport.publish puts on a DDS topic, as
// the same type, each with its publisher's timestamp: a timed source.
//
// Purpose: the receiving half of a graph split across processes. Each sample is checked (its
//          type and layout version against the `type` parameter) and decoded by the type's codec;
//          the packet keeps the timestamp it had in the publishing pipeline (its frame index is the
//          subscriber's count, as for every timed source; a coordinate frame travels in the body).
//          Counted: received_count; lost_count, the gaps in each publisher's sequence numbers (a
//          best-effort loss, or history_depth overflowing); late_count, each deadline_ms that
//          passed without a sample; publishers_lost_count, publishers that left without ending
//          their stream (a killed process, seen when its DDS lease expires: LeaseDuration in the
//          domain configuration); out_of_order_count, samples not later than the last one
//          emitted (several publishers on one topic), dropped.
//          The stream ends when every publisher that was seen has ended or left. With none
//          matched after wait_timeout_ms, the run fails naming the topic. Waiting for a sample
//          blocks the run's replay clock (like a live camera): a Ctrl-C is acted on at the next
//          sample or when the publishers leave.
// Output:  packets  (the `type` parameter)  the packets received.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe transport.subscribe`.
//
//   - id: receive
//     stage: transport.subscribe
//     params: {topic: robot1/positions, type: positions}
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <visionpipe/visionpipe.hpp>

#include "dds_link.hpp"
#include "qos_params.hpp"

namespace visionpipe::transport {

class Subscribe final : public Stage {
 public:
  static constexpr std::string_view kName = "transport.subscribe";
  static constexpr std::string_view kSummary =
      "a timed source of the packets published on a DDS topic (Cyclone DDS), with their timestamps";
  static constexpr TypedByParamOutputPort kPackets{"packets", "the packets received", "type"};

  struct Params : TopicParams {
    double wait_timeout_ms = 30000.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit Subscribe(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  std::optional<std::int64_t> next_timestamp_ns() override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

 private:
  // A sample's header against the parameters: its type and layout version.
  void check_header(const SampleHeader& header) const;
  // The stream ends: the publishers that left without ending it counted, the deadline misses frozen.
  void finish(int matched_ever, int ended);

  Params params_;
  const OpenContext* log_ = nullptr;
  const PacketTypeInfo* type_ = nullptr;
  std::unique_ptr<DdsReader> reader_;
  std::optional<ReceivedSample> pending_;  // announced by next_timestamp_ns, emitted by process
  std::optional<std::int64_t> last_timestamp_;
  struct PublisherState {
    std::uint64_t next_sequence = 0;
    bool ended = false;
  };
  std::map<std::uint64_t, PublisherState> publishers_;
  bool finished_ = false;
  std::uint64_t received_ = 0, lost_ = 0, late_ = 0, out_of_order_ = 0, publishers_lost_ = 0;
};

}  // namespace visionpipe::transport
