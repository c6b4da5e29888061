// The parameters transport.publish and transport.subscribe share: the topic, the packet type it
// carries, the DDS domain and the QoS. Both stages' Params derive from TopicParams and declare
// these with declare_topic_params, so the two sides name and check them alike.
#pragma once

#include <string>

#include <visionpipe/visionpipe.hpp>

#include "dds_link.hpp"

namespace visionpipe::transport {

struct TopicParams {
  std::string topic;
  std::string type;
  int domain_id = 0;
  std::string reliability = "reliable";
  int history_depth = 0;
  double deadline_ms = 0.0;
};

// The topic name as DDS takes it: letters, digits, '_' and '/', not empty; empty when it is fine.
std::string topic_name_problem(const std::string& topic);

QosSettings qos_of(const TopicParams& params);

template <class P>
void declare_topic_params(ParamBinder<P>& b) {
  b.field("topic", static_cast<std::string P::*>(&P::topic),
          "the DDS topic's name; a publisher and its subscribers name the same one")
      .required()
      .check({"letters, digits, '_' and '/'", [](const ParamValue& v) { return topic_name_problem(std::get<std::string>(v)); }});
  b.field("type", static_cast<std::string P::*>(&P::type),
          "the packet type the topic carries (e.g. points3d): the port's type, checked at validate")
      .required();
  b.field("domain_id", static_cast<int P::*>(&P::domain_id), "the DDS domain; only its participants see each other")
      .range(0, 230);
  b.field("reliability", static_cast<std::string P::*>(&P::reliability),
          "reliable: retransmitted until acknowledged; best_effort: sent once, a loss is a gap")
      .choices({"reliable", "best_effort"});
  b.field("history_depth", static_cast<int P::*>(&P::history_depth),
          "samples the writer and reader keep (older ones are replaced, a gap); 0 = keep all")
      .unit("samples")
      .range(0, 1000000);
  b.field("deadline_ms", static_cast<double P::*>(&P::deadline_ms),
          "a sample is expected within this period (a subscriber counts each miss: late_count); 0 = none")
      .unit("ms")
      .range(0, 3.6e6);
}

}  // namespace visionpipe::transport
