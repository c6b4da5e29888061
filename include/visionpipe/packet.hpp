// visionpipe SDK: packets, the values that travel along the edges of a graph.
//
// A Packet is a shared, immutable, type-tagged value plus the frame it belongs to. Copying a Packet
// copies a shared_ptr, never the payload: an image goes through any number of stages without a
// deep copy. Stages must treat what they receive as read-only (a cv::Mat inside an Image shares its
// buffer with every other holder; write into your own Mat instead).
//
// Packet types are named by a registry string (e.g. "image"). The core type-checks connections by
// name at validate time, so type identity works across shared libraries built with hidden
// visibility, where typeid comparisons are unreliable. A plugin adds its own packet type with
// VISIONPIPE_PACKET_TYPE(MyType, "myplugin.my_type", "one-line doc") at namespace scope.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "visionpipe/error.hpp"

namespace visionpipe {

// Specialised (through VISIONPIPE_PACKET_TYPE) for every packet type: kName and kDoc.
template <class T>
struct PacketTraits;

// Optional, for inputs with the `interpolate` policy: a packet type that can be blended in time
// specialises Interpolation<T> with
//   static T blend(const T& before, const T& after, double weight);  // weight in [0, 1]: 0 = before
// (see types.hpp for the SDK's own). The registry records it with the type; validate refuses an
// `interpolate` input whose type has none.
template <class T>
struct Interpolation;

template <class T>
concept Interpolable = requires(const T& a, const T& b, double w) {
  { Interpolation<T>::blend(a, b, w) };
};

// Port type that accepts a packet of any type (for generic sinks such as a recorder).
inline constexpr std::string_view kAnyPacketType = "any";

class Packet {
 public:
  Packet() = default;

  // Wrap a value. The frame index and timestamp are normally set by the executor's put().
  template <class T>
  static Packet make(T value, std::uint64_t frame_index = 0, std::int64_t timestamp_ns = 0) {
    using V = std::decay_t<T>;
    Packet p;
    p.data_ = std::make_shared<const V>(std::move(value));
    p.type_ = std::string(PacketTraits<V>::kName);
    p.frame_index_ = frame_index;
    p.timestamp_ns_ = timestamp_ns;
    return p;
  }

  // Wrap an already shared value without copying it.
  template <class T>
  static Packet share(std::shared_ptr<const T> value, std::uint64_t frame_index = 0,
                      std::int64_t timestamp_ns = 0) {
    Packet p;
    p.data_ = std::move(value);
    p.type_ = std::string(PacketTraits<T>::kName);
    p.frame_index_ = frame_index;
    p.timestamp_ns_ = timestamp_ns;
    return p;
  }

  bool empty() const noexcept { return data_ == nullptr; }
  explicit operator bool() const noexcept { return data_ != nullptr; }
  const std::string& type() const noexcept { return type_; }
  std::uint64_t frame_index() const noexcept { return frame_index_; }
  std::int64_t timestamp_ns() const noexcept { return timestamp_ns_; }

  template <class T>
  bool holds() const noexcept {
    return data_ && type_ == PacketTraits<T>::kName;
  }

  // The payload, shared. Throws visionpipe::Error when the packet is empty or of another type.
  template <class T>
  std::shared_ptr<const T> as() const {
    if (!data_) VP_THROW("expected a packet of type '" << PacketTraits<T>::kName << "', got none");
    if (type_ != PacketTraits<T>::kName)
      VP_THROW("expected a packet of type '" << PacketTraits<T>::kName << "', got '" << type_ << "'");
    return std::static_pointer_cast<const T>(data_);
  }

  // Same frame and timestamp, other payload: what a stage uses to stamp its outputs.
  Packet with_frame(std::uint64_t frame_index, std::int64_t timestamp_ns) const {
    Packet p = *this;
    p.frame_index_ = frame_index;
    p.timestamp_ns_ = timestamp_ns;
    return p;
  }

  // Identity of the payload (for tests that prove no copy happened).
  const void* payload_address() const noexcept { return data_.get(); }

 private:
  std::shared_ptr<const void> data_;
  std::string type_;
  std::uint64_t frame_index_ = 0;
  std::int64_t timestamp_ns_ = 0;
};

}  // namespace visionpipe

// Declare T as a packet type named NAME ("family.type" for plugin types). At global namespace scope.
#define VISIONPIPE_PACKET_TYPE(T, NAME, DOC)                 \
  template <>                                                \
  struct visionpipe::PacketTraits<T> {                       \
    static constexpr std::string_view kName = NAME;          \
    static constexpr std::string_view kDoc = DOC;            \
  }
