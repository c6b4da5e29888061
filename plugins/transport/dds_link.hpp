// The Cyclone DDS side of the transport stages (C API, dds/dds.h): one writer or reader of the
// PacketSample topic type (packet_sample.idl) on a named topic, with the QoS the stages take as
// parameters. Used by transport.publish / transport.subscribe, their tests and the benchmark.
//
// Participants are shared per domain within a process (one RTPS participant, its threads and
// sockets, however many topics). Which network DDS uses is its configuration's business:
// share/transport/loopback.xml binds to 127.0.0.1 only (the tests set CYCLONEDDS_URI to it).
// Every failure of the DDS API is a visionpipe::Error naming the topic and DDS's reason.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace visionpipe::transport {

struct QosSettings {
  bool reliable = true;     // false: best effort
  int history_depth = 0;    // samples kept per writer and reader; 0: keep all
  double deadline_ms = 0;   // the period a sample is expected within; 0: none
  // Reliable writers: how long a write may block on a full history before it fails.
  std::chrono::milliseconds max_blocking{10000};
};

// What travels beside the bytes (the IDL's fields but the payload).
struct SampleHeader {
  std::string type_name;
  std::uint32_t layout_version = 0;
  std::int64_t timestamp_ns = 0;
  std::uint64_t frame_index = 0;
  std::uint64_t sequence = 0;
  bool end_of_stream = false;
};

struct ReceivedSample {
  SampleHeader header;
  std::string payload;
  std::uint64_t publisher = 0;  // the writer's instance handle: sequences are per publisher
};

class DdsWriter {
 public:
  DdsWriter(int domain_id, const std::string& topic, const QosSettings& qos);
  ~DdsWriter();
  DdsWriter(const DdsWriter&) = delete;
  DdsWriter& operator=(const DdsWriter&) = delete;

  void write(const SampleHeader& header, std::string_view payload);
  // Readers currently matched, and all that ever matched.
  int matched_subscribers() const;
  int matched_subscribers_total() const;
  // Reliable: true once every matched reader acknowledged everything written.
  bool wait_for_acks(std::chrono::milliseconds timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class DdsReader {
 public:
  DdsReader(int domain_id, const std::string& topic, const QosSettings& qos);
  ~DdsReader();
  DdsReader(const DdsReader&) = delete;
  DdsReader& operator=(const DdsReader&) = delete;

  // The next sample with data, waiting up to `timeout`; nullopt when none came.
  std::optional<ReceivedSample> take(std::chrono::milliseconds timeout);
  // Writers currently matched, and all that ever matched.
  int matched_publishers() const;
  int matched_publishers_total() const;
  // Times a deadline (QosSettings::deadline_ms) passed without a sample.
  std::uint64_t deadline_missed_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace visionpipe::transport
