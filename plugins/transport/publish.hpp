// transport.publish — puts every packet of its input on a DDS topic, for a pipeline in another
// process (or on another machine) to read with transport.subscribe.
//
// Purpose: split one graph across processes without rewriting its stages (the cooperative robots
//          exchanging positions). Each packet is encoded by its type's codec (codec.hpp: the
//          envelope with type, layout version, frame index and timestamp, then the body) and sent
//          as one PacketSample (packet_sample.idl) with a sequence number, so that a subscriber
//          counts what it missed. The input's type is the `type` parameter, checked at validate
//          like any port's; `visionpipe validate pub.yaml sub.yaml` checks both sides agree.
//          With wait_for_subscribers > 0, open() waits (up to wait_timeout_ms) for that many
//          subscribers, so that nothing is sent before anyone listens (DDS keeps no history for
//          late joiners here). close() sends an end-of-stream sample and, reliable, waits for
//          every subscriber to acknowledge everything (up to wait_timeout_ms), so a subscriber
//          ends its stream cleanly; a subscriber that left before the end (a killed process) is
//          counted (subscribers_lost_count) and logged.
// Input:   packets  (the `type` parameter)  the packets to publish.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe transport.publish`.
//
//   - id: send
//     stage: transport.publish
//     inputs: {packets: scene.positions}
//     params: {topic: robot1/positions, type: positions, wait_for_subscribers: 1}
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <visionpipe/visionpipe.hpp>

#include "dds_link.hpp"
#include "qos_params.hpp"

namespace visionpipe::transport {

class Publish final : public Stage {
 public:
  static constexpr std::string_view kName = "transport.publish";
  static constexpr std::string_view kSummary = "publishes its input's packets on a DDS topic (Cyclone DDS)";
  static constexpr AnyInputPort kPackets{.name = "packets", .doc = "the packets to publish", .type_param = "type"};

  struct Params : TopicParams {
    int wait_for_subscribers = 0;
    double wait_timeout_ms = 10000.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit Publish(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

 private:
  // Counts the subscribers that left so far, and logs it (on the call's context, when there is one).
  void note_subscribers_left(const ProcessContext* ctx);

  Params params_;
  const PacketTypeInfo* type_ = nullptr;
  const OpenContext* log_ = nullptr;
  std::unique_ptr<DdsWriter> writer_;
  std::uint64_t sent_ = 0;
  std::uint64_t sent_bytes_ = 0;
  int subscribers_lost_ = 0;
  bool ended_ = false;
};

}  // namespace visionpipe::transport
