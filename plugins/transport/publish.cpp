#include "publish.hpp"

#include <chrono>
#include <thread>

namespace visionpipe::transport {

void Publish::Params::declare(ParamBinder<Params>& b) {
  declare_topic_params(b);
  b.field("wait_for_subscribers", &Params::wait_for_subscribers,
          "open() waits until this many subscribers listen (0: start at once; what is sent before a "
          "subscriber joins, it never sees)")
      .range(0, 1000);
  b.field("wait_timeout_ms", &Params::wait_timeout_ms,
          "how long open() waits for the subscribers and close() for their acknowledgements")
      .unit("ms")
      .range(0, 3.6e6);
}

Contract Publish::contract() {
  return Contract{}
      .input(kPackets)
      .topic(TopicSpec::Role::kPublish, "topic", kPackets.name)
      .metric("sent_count", "count", MetricGoal::kNone, "packets published")
      .metric("sent_bytes", "bytes", MetricGoal::kNone, "encoded bytes published (envelopes included)")
      .metric("subscribers_lost_count", "count", MetricGoal::kLower,
              "subscribers that left before the end of the stream (a stopped or killed process)");
}

void Publish::open(const OpenContext& ctx) {
  log_ = &ctx;  // the executor and the harness keep the open context until close() returns
  type_ = ctx.packet_type(params_.type);
  if (!type_ || !type_->encode)
    VP_THROW("packet type '" << params_.type << "' has no codec (Codec<T>, codec.hpp): it cannot leave the process");
  QosSettings qos = qos_of(params_);
  qos.max_blocking = std::chrono::milliseconds(static_cast<std::int64_t>(params_.wait_timeout_ms));
  writer_ = std::make_unique<DdsWriter>(params_.domain_id, params_.topic, qos);
  if (params_.wait_for_subscribers == 0) return;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::microseconds(static_cast<std::int64_t>(params_.wait_timeout_ms * 1000));
  while (writer_->matched_subscribers() < params_.wait_for_subscribers) {
    if (std::chrono::steady_clock::now() >= deadline)
      VP_THROW("topic '" << params_.topic << "': " << writer_->matched_subscribers() << " of "
                         << params_.wait_for_subscribers << " subscribers after " << params_.wait_timeout_ms
                         << " ms (wait_for_subscribers); is the subscribing pipeline running, on domain "
                         << params_.domain_id << "?");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ctx.log(LogLevel::kInfo, "topic '" + params_.topic + "': " + std::to_string(writer_->matched_subscribers()) +
                               " subscriber(s) listening");
}

void Publish::note_subscribers_left(const ProcessContext* ctx) {
  const int left = writer_->matched_subscribers_total() - writer_->matched_subscribers();
  if (left <= subscribers_lost_) return;
  subscribers_lost_ = left;
  const std::string message = "topic '" + params_.topic + "': " + std::to_string(left) +
                              " subscriber(s) left before the end of the stream (stopped or killed)";
  if (ctx) ctx->log(LogLevel::kWarning, message);
  if (!ctx && log_) log_->log(LogLevel::kWarning, message);
}

void Publish::process(ProcessContext& ctx) {
  const Packet* packet = ctx.input(kPackets.name);
  if (!packet || packet->empty()) return;
  const std::string bytes = type_->encode(*packet);
  SampleHeader header{params_.type, type_->layout_version, packet->timestamp_ns(), packet->frame_index(), sent_, false};
  writer_->write(header, bytes);
  ++sent_;
  sent_bytes_ += bytes.size();
  note_subscribers_left(&ctx);
}

void Publish::close() {
  if (!writer_ || ended_) return;
  ended_ = true;
  // Who left before the end is counted now: after the end-of-stream sample, leaving is normal.
  note_subscribers_left(nullptr);
  SampleHeader end{params_.type, type_->layout_version, 0, 0, sent_, true};
  writer_->write(end, {});
  if (params_.reliability == "reliable")
    writer_->wait_for_acks(std::chrono::milliseconds(static_cast<std::int64_t>(params_.wait_timeout_ms)));
  writer_.reset();
}

Metrics Publish::metrics() const {
  Metrics m;
  m.values["sent_count"] = static_cast<double>(sent_);
  m.values["sent_bytes"] = static_cast<double>(sent_bytes_);
  m.values["subscribers_lost_count"] = subscribers_lost_;
  return m;
}

}  // namespace visionpipe::transport
