// Fuzzes the packet decoders (include/visionpipe/codec.hpp): bytes from another process -> a
// packet of the type they name, or a visionpipe::Error naming the type and the field. Every SDK
// type's decoder is tried on every input (the registry's entries, as a transport finds them).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "visionpipe/core/registry.hpp"
#include "visionpipe/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const visionpipe::core::Registry registry;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (const visionpipe::PacketTypeInfo& type : registry.packet_types()) {
    if (!type.decode) continue;
    try {
      const visionpipe::Packet packet = type.decode(bytes);
      // What decodes encodes again to the same bytes: the layout has one spelling per value.
      if (type.encode(packet) != bytes) __builtin_trap();
    } catch (const visionpipe::Error&) {
    }
  }
  return 0;
}
