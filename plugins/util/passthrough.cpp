#include "passthrough.hpp"

namespace visionpipe::util {

void Passthrough::process(ProcessContext& ctx) {
  // Forward the packet itself: the payload stays shared, only the envelope is copied.
  if (const Packet* in = ctx.input(kIn.name)) ctx.emit(kOut.name, *in);
}

}  // namespace visionpipe::util
