#include "subscribe.hpp"

#include <algorithm>
#include <chrono>

namespace visionpipe::transport {

namespace {
// How long one wait for a sample lasts before the publishers' state is looked at again.
constexpr std::chrono::milliseconds kPollInterval{50};
}  // namespace

void Subscribe::Params::declare(ParamBinder<Params>& b) {
  declare_topic_params(b);
  b.field("wait_timeout_ms", &Params::wait_timeout_ms,
          "how long to wait for a first publisher before the run fails")
      .unit("ms")
      .range(1, 3.6e6);
}

Contract Subscribe::contract() {
  return Contract{}
      .output(kPackets)
      .timed_source()
      .topic(TopicSpec::Role::kSubscribe, "topic", kPackets.name)
      .metric("received_count", "count", MetricGoal::kNone, "packets received and emitted")
      .metric("lost_count", "count", MetricGoal::kLower, "samples missing from the publishers' sequence numbers")
      .metric("late_count", "count", MetricGoal::kLower, "deadlines (deadline_ms) that passed without a sample")
      .metric("publishers_lost_count", "count", MetricGoal::kLower,
              "publishers that left without ending their stream (a killed process)")
      .metric("out_of_order_count", "count", MetricGoal::kLower,
              "samples not later than the previous one (several publishers on the topic), dropped");
}

void Subscribe::open(const OpenContext& ctx) {
  log_ = &ctx;  // the executor and the harness keep the open context until close() returns
  type_ = ctx.packet_type(params_.type);
  if (!type_ || !type_->decode)
    VP_THROW("packet type '" << params_.type << "' has no codec (Codec<T>, codec.hpp): it cannot be received");
  reader_ = std::make_unique<DdsReader>(params_.domain_id, params_.topic, qos_of(params_));
}

void Subscribe::check_header(const SampleHeader& header) const {
  if (header.type_name != params_.type)
    VP_THROW("topic '" << params_.topic << "' carries '" << header.type_name << "' packets, but this subscriber's type is '"
                       << params_.type << "' (run `visionpipe validate` with both pipelines to check them together)");
  if (header.layout_version != type_->layout_version)
    VP_THROW("topic '" << params_.topic << "': the publisher writes '" << header.type_name << "' in layout "
                       << header.layout_version << ", this build reads layout " << type_->layout_version
                       << " (build both sides from one visionpipe version)");
}

std::optional<std::int64_t> Subscribe::next_timestamp_ns() {
  if (pending_) return pending_->header.timestamp_ns;
  if (finished_ || !reader_) return std::nullopt;
  const auto started = std::chrono::steady_clock::now();
  while (true) {
    std::optional<ReceivedSample> sample = reader_->take(kPollInterval);
    if (sample) {
      PublisherState& publisher = publishers_[sample->publisher];
      if (sample->header.sequence > publisher.next_sequence) lost_ += sample->header.sequence - publisher.next_sequence;
      publisher.next_sequence = std::max(publisher.next_sequence, sample->header.sequence + 1);
      if (sample->header.end_of_stream) {
        publisher.ended = true;
        continue;
      }
      check_header(sample->header);
      if (last_timestamp_ && sample->header.timestamp_ns <= *last_timestamp_) {
        ++out_of_order_;
        continue;
      }
      pending_ = std::move(sample);
      return pending_->header.timestamp_ns;
    }
    // No sample: has the stream ended? Every publisher that matched ended or left. (A publisher
    // that ended may still be matched while it waits for acknowledgements.)
    const int matched = reader_->matched_publishers();
    const int matched_ever = reader_->matched_publishers_total();
    const int ended = static_cast<int>(
        std::count_if(publishers_.begin(), publishers_.end(), [](const auto& p) { return p.second.ended; }));
    if (matched_ever > 0 && (matched == 0 || (ended >= matched_ever && matched <= ended))) {
      finish(matched_ever, ended);
      return std::nullopt;
    }
    if (matched_ever == 0 &&
        std::chrono::steady_clock::now() - started > std::chrono::duration<double, std::milli>(params_.wait_timeout_ms))
      VP_THROW("topic '" << params_.topic << "': no publisher after " << params_.wait_timeout_ms
                         << " ms (wait_timeout_ms); is the publishing pipeline running, on domain " << params_.domain_id
                         << "?");
  }
}

void Subscribe::finish(int matched_ever, int ended) {
  finished_ = true;
  late_ = reader_->deadline_missed_count();
  publishers_lost_ = static_cast<std::uint64_t>(std::max(0, matched_ever - ended));
  if (publishers_lost_ > 0 && log_)
    log_->log(LogLevel::kWarning, "topic '" + params_.topic + "': " + std::to_string(publishers_lost_) +
                                      " publisher(s) left without ending the stream (stopped or killed); the "
                                      "stream ends with the " + std::to_string(received_) + " packets received");
}

void Subscribe::process(ProcessContext& ctx) {
  if (!pending_) {  // only after the stream ended: the executor does not call then
    ctx.end_of_stream();
    return;
  }
  ReceivedSample sample = std::move(*pending_);
  pending_.reset();
  Packet packet = type_->decode(sample.payload);
  last_timestamp_ = sample.header.timestamp_ns;
  ++received_;
  ctx.set_timestamp_ns(sample.header.timestamp_ns);
  ctx.emit(kPackets.name, std::move(packet));
}

void Subscribe::close() {
  if (reader_ && !finished_) late_ = reader_->deadline_missed_count();
  reader_.reset();
}

Metrics Subscribe::metrics() const {
  Metrics m;
  m.values["received_count"] = static_cast<double>(received_);
  m.values["lost_count"] = static_cast<double>(lost_);
  m.values["late_count"] = static_cast<double>(late_);
  m.values["publishers_lost_count"] = static_cast<double>(publishers_lost_);
  m.values["out_of_order_count"] = static_cast<double>(out_of_order_);
  return m;
}

}  // namespace visionpipe::transport
