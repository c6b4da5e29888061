#include "qos_params.hpp"

#include <cctype>

namespace visionpipe::transport {

std::string topic_name_problem(const std::string& topic) {
  if (topic.empty()) return "is empty";
  for (char c : topic)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '/')
      return std::string("has '") + c + "': a topic name takes letters, digits, '_' and '/'";
  return {};
}

QosSettings qos_of(const TopicParams& params) {
  QosSettings qos;
  qos.reliable = params.reliability == "reliable";
  qos.history_depth = params.history_depth;
  qos.deadline_ms = params.deadline_ms;
  return qos;
}

}  // namespace visionpipe::transport
