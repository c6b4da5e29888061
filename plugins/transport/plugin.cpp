#include "publish.hpp"
#include "subscribe.hpp"

VISIONPIPE_PLUGIN("transport", "0.1.0", "pipelines in several processes: packets over DDS (Eclipse Cyclone DDS)") {
  registrar.add<visionpipe::transport::Publish>();
  registrar.add<visionpipe::transport::Subscribe>();
}
