// visionpipe SDK: packet codecs, a packet to bytes and back, for a transport between processes
// (and for recording packets to files).
//
// A packet type has a codec when it specialises Codec<T> (at global scope, like PacketTraits):
//
//   template <> struct visionpipe::Codec<MyType> {
//     static constexpr std::uint32_t kLayoutVersion = 1;  // bump when the byte layout changes
//     static void encode(const MyType& value, ByteWriter& out);
//     static MyType decode(ByteReader& in);               // throws visionpipe::Error on bad bytes
//   };
//
// The type's owner writes it once, beside VISIONPIPE_PACKET_TYPE (the SDK's own: types.hpp,
// geometry_types.hpp); the registry records it with the type (PacketTypeInfo::layout_version,
// encode, decode). encode_packet / decode_packet wrap the
// body in an envelope: "VPK1", the type name, the layout version, frame index and timestamp, so a
// receiver refuses bytes of another type or layout instead of misreading them. Every SDK type has
// a codec. Bytes are little-endian, doubles IEEE-754 binary64. Decoding trusts nothing: a
// count is checked against the bytes left before anything is allocated, and every failure names
// the type and the field.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <opencv2/core.hpp>

#include "visionpipe/error.hpp"
#include "visionpipe/packet.hpp"

namespace visionpipe {

// The layout is the host's byte order read as little-endian; every platform the project builds on
// (x86-64, arm64) is little-endian.
static_assert(std::endian::native == std::endian::little, "the packet codecs assume a little-endian host");

template <class T>
struct Codec;

class ByteWriter {
 public:
  explicit ByteWriter(std::string& out) : out_(out) {}
  template <class N>
    requires std::is_arithmetic_v<N>
  void number(N value) {
    char bytes[sizeof(N)];
    std::memcpy(bytes, &value, sizeof(N));
    out_.append(bytes, sizeof(N));
  }
  void count(size_t n) { number<std::uint64_t>(n); }
  void text(std::string_view s) {
    count(s.size());
    out_.append(s.data(), s.size());
  }
  void point(const cv::Point3d& p) { numbers(&p.x, 3); }
  template <int R, int C>
  void matrix(const cv::Matx<double, R, C>& m) { numbers(m.val, R * C); }
  void rect(const cv::Rect& r) {
    for (int v : {r.x, r.y, r.width, r.height}) number<std::int32_t>(v);
  }
  void size(const cv::Size& s) {
    number<std::int32_t>(s.width);
    number<std::int32_t>(s.height);
  }
  // rows, cols, OpenCV type, then the pixels row by row (any cv::Mat, continuous or not).
  void mat(const cv::Mat& m) {
    number<std::int32_t>(m.rows);
    number<std::int32_t>(m.cols);
    number<std::int32_t>(m.type());
    const size_t row_bytes = m.cols * m.elemSize();
    for (int r = 0; r < m.rows; ++r) out_.append(m.ptr<char>(r), row_bytes);
  }
  void numbers(const double* values, size_t n) {
    for (size_t i = 0; i < n; ++i) number(values[i]);
  }

 private:
  std::string& out_;
};

class ByteReader {
 public:
  // `type` names the packet type in messages.
  ByteReader(std::string_view bytes, std::string_view type) : bytes_(bytes), type_(type) {}

  template <class N>
    requires std::is_arithmetic_v<N>
  N number(std::string_view field) {
    need(sizeof(N), field);
    N value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(N));
    pos_ += sizeof(N);
    return value;
  }
  // A count of items of at least `item_bytes` each: refused when the bytes left cannot hold them.
  size_t count(std::string_view field, size_t item_bytes) {
    const std::uint64_t n = number<std::uint64_t>(field);
    if (item_bytes > 0 && n > left() / item_bytes)
      fail(field, "claims " + std::to_string(n) + " entries, but only " + std::to_string(left()) + " bytes are left");
    return static_cast<size_t>(n);
  }
  std::string text(std::string_view field) {
    const size_t n = count(field, 1);
    std::string s(bytes_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  cv::Point3d point(std::string_view field) {
    cv::Point3d p;
    p.x = number<double>(field);
    p.y = number<double>(field);
    p.z = number<double>(field);
    return p;
  }
  template <int R, int C>
  cv::Matx<double, R, C> matrix(std::string_view field) {
    cv::Matx<double, R, C> m;
    for (int i = 0; i < R * C; ++i) m.val[i] = number<double>(field);
    return m;
  }
  cv::Rect rect(std::string_view field) {
    cv::Rect r;
    r.x = number<std::int32_t>(field);
    r.y = number<std::int32_t>(field);
    r.width = number<std::int32_t>(field);
    r.height = number<std::int32_t>(field);
    return r;
  }
  cv::Size size(std::string_view field) {
    const int w = number<std::int32_t>(field), h = number<std::int32_t>(field);
    return {w, h};
  }
  cv::Mat mat(std::string_view field) {
    const int rows = number<std::int32_t>(field), cols = number<std::int32_t>(field), type = number<std::int32_t>(field);
    if (rows < 0 || cols < 0) fail(field, "has a negative size");
    if ((rows == 0) != (cols == 0)) fail(field, "has no pixels in one dimension only");
    if (CV_MAT_DEPTH(type) > CV_64F || CV_MAT_CN(type) < 1 || CV_MAT_CN(type) > 4 || (type & ~CV_MAT_TYPE_MASK) != 0)
      fail(field, "has an unknown pixel type " + std::to_string(type));
    const size_t elem = static_cast<size_t>(CV_ELEM_SIZE(type));
    if (rows > 0 && cols > 0 &&
        (static_cast<size_t>(cols) > left() / elem || static_cast<size_t>(rows) > left() / (elem * static_cast<size_t>(cols))))
      fail(field, "claims " + std::to_string(rows) + "x" + std::to_string(cols) + " pixels, more than the " +
                      std::to_string(left()) + " bytes left");
    cv::Mat m(rows, cols, type);
    const size_t n = m.total() * elem;
    if (n > 0) std::memcpy(m.data, bytes_.data() + pos_, n);
    pos_ += n;
    return m;
  }

  size_t left() const { return bytes_.size() - pos_; }
  // After the body: bytes beyond it mean another layout was written.
  void expect_end() {
    if (left() != 0) fail("body", std::to_string(left()) + " bytes follow the last field");
  }
  [[noreturn]] void fail(std::string_view field, const std::string& problem) const {
    VP_THROW("cannot decode a '" << type_ << "' packet: '" << field << "' " << problem << " (at byte " << pos_ << ")");
  }

 private:
  void need(size_t n, std::string_view field) {
    if (left() < n) fail(field, "is cut off: " + std::to_string(n) + " bytes needed, " + std::to_string(left()) + " left");
  }
  std::string_view bytes_;
  std::string_view type_;
  size_t pos_ = 0;
};

template <class T>
concept Encodable = requires(const T& value, ByteWriter& out, ByteReader& in) {
  { Codec<T>::kLayoutVersion };
  { Codec<T>::encode(value, out) };
  { Codec<T>::decode(in) };
};

inline constexpr std::string_view kPacketMagic = "VPK1";

// The envelope and body of `value` stamped with `frame_index` and `timestamp_ns`.
template <Encodable T>
std::string encode_packet(const T& value, std::uint64_t frame_index, std::int64_t timestamp_ns) {
  std::string out(kPacketMagic);
  ByteWriter w(out);
  w.text(PacketTraits<T>::kName);
  w.number<std::uint32_t>(Codec<T>::kLayoutVersion);
  w.number<std::uint64_t>(frame_index);
  w.number<std::int64_t>(timestamp_ns);
  Codec<T>::encode(value, w);
  return out;
}

// What precedes the body; read_envelope leaves the reader at the body.
struct PacketEnvelope {
  std::string type;
  std::uint32_t layout_version = 0;
  std::uint64_t frame_index = 0;
  std::int64_t timestamp_ns = 0;
};
inline PacketEnvelope read_envelope(ByteReader& in) {
  for (char c : kPacketMagic)
    if (in.number<char>("magic") != c) in.fail("magic", "is not \"VPK1\": these bytes are not a visionpipe packet");
  PacketEnvelope e;
  e.type = in.text("type");
  e.layout_version = in.number<std::uint32_t>("layout_version");
  e.frame_index = in.number<std::uint64_t>("frame_index");
  e.timestamp_ns = in.number<std::int64_t>("timestamp_ns");
  return e;
}

// A packet of type T from encode_packet's bytes; an error for another type, another layout
// version, cut-off or trailing bytes, or a field out of its range.
template <Encodable T>
Packet decode_packet(std::string_view bytes) {
  ByteReader in(bytes, PacketTraits<T>::kName);
  const PacketEnvelope e = read_envelope(in);
  if (e.type != PacketTraits<T>::kName) in.fail("type", "is '" + e.type + "', expected '" + std::string(PacketTraits<T>::kName) + "'");
  if (e.layout_version != Codec<T>::kLayoutVersion)
    in.fail("layout_version", "is " + std::to_string(e.layout_version) + "; this build reads layout " +
                                  std::to_string(Codec<T>::kLayoutVersion));
  T value = Codec<T>::decode(in);
  in.expect_end();
  return Packet::make(std::move(value), e.frame_index, e.timestamp_ns);
}

}  // namespace visionpipe
