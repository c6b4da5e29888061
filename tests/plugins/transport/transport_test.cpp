// transport.publish / transport.subscribe and the DDS link under them (plugins/transport), on
// the loopback interface (share/transport/loopback.xml): every SDK packet type round-trips
// byte-exact through its codec and DDS, with its timestamp; a subscriber counts gaps in the
// sequence numbers (lost_count), missed deadlines (late_count) and publishers that left without
// ending the stream; a sample of another type, a layout this build cannot read and a topic nobody
// publishes are refused naming the topic.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <thread>

#include <opencv2/core.hpp>

#include <visionpipe/codec.hpp>
#include <visionpipe/geometry_types.hpp>
#include <visionpipe/plugin.hpp>
#include <visionpipe/types.hpp>

#include "../stage_test_support.hpp"
#include "dds_link.hpp"
#include "visionpipe/core/registry.hpp"

namespace {

using namespace vp_test;
using namespace visionpipe;
using namespace std::chrono_literals;
using transport::DdsReader;
using transport::DdsWriter;
using transport::QosSettings;
using transport::SampleHeader;

class Transport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string uri = "file://" + std::string(VISIONPIPE_SOURCE_DIR) + "/share/transport/loopback.xml";
    ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  }
  // A topic no other test (or test process) uses.
  static std::string topic(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return "vp_test/" + std::to_string(::getpid()) + "/" + info->name() + "/" + name;
  }
};

// One packet of every SDK type, with values in every field.
std::vector<Packet> one_of_each_sdk_type() {
  std::vector<Packet> out;
  cv::Mat pixels(48, 64, CV_8UC3);
  cv::randu(pixels, 0, 255);
  out.push_back(Packet::make(Image{pixels, "cam0", "frame7.png"}));
  Disparity d;
  d.values = cv::Mat(6, 9, CV_32FC1, cv::Scalar(3.25f));
  d.values.at<float>(2, 2) = Disparity::kInvalid;
  d.min_disparity = -4;
  d.num_disparities = 64;
  d.camera = "left";
  out.push_back(Packet::make(d));
  Detections det;
  det.items = {{{1.5, 2.5, 30, 40}, 0.9, 3, "ball"}};
  det.camera = "cam0";
  det.image_size = {640, 480};
  out.push_back(Packet::make(det));
  Points3D p;
  p.points = {{1.5, -0.25, 3.0}, {0.1, 0.2, 1e-9}};
  p.ids = {4, 7};
  p.covariance = {cv::Matx33d::eye() * 1e-4, cv::Matx33d::eye()};
  p.frame = "body";
  out.push_back(Packet::make(p));
  RigidTransform t;
  t.rotation = cv::Matx33d(0, -1, 0, 1, 0, 0, 0, 0, 1);
  t.translation = {1, 2, 3};
  t.from_frame = "camera0";
  t.to_frame = "body";
  out.push_back(Packet::make(t));
  ImuSample s;
  s.roll = 0.1;
  s.angular_velocity = {0.01, 0.02, 0.03};
  s.linear_acceleration = {0, 0, 9.81};
  s.frame = "imu";
  out.push_back(Packet::make(s));
  out.push_back(Packet::make(Scalar{1.0132, "bar"}));
  Metrics m;
  m.values = {{"pressure_pa", 101325}, {"nothing", std::numeric_limits<double>::quiet_NaN()}};
  out.push_back(Packet::make(m));
  StereoGeometry g;
  g.P1 = cv::Matx34d(200, 0, 320, 0, 0, 200, 240, 0, 0, 0, 1, 0);
  g.P2 = g.P1;
  g.P2(0, 3) = -20;
  g.baseline_m = 0.1;
  g.image_size = {640, 480};
  g.left_camera = "pair0_left";
  g.frame = "pair0";
  out.push_back(Packet::make(g));
  out.push_back(Packet::make(Roi{{5, 6, 70, 80}, "left"}));
  return out;
}

// The packet re-stamped (frame index and timestamp are the envelope's).
Packet stamped(const PacketTypeInfo& type, const Packet& p, std::uint64_t frame, std::int64_t timestamp_ns) {
  Packet copy = type.decode(type.encode(p));
  return copy.with_frame(frame, timestamp_ns);
}

// Runs a subscriber harness to the end of its stream on a thread of its own (its open() and its
// waits for samples block, as in a run) while the test publishes; join() returns what it threw.
class SubscriberThread {
 public:
  explicit SubscriberThread(visionpipe::testing::StageHarness& h)
      : thread_([this, &h] {
          try {
            while (h.run_frame()) {
            }
            h.close();
          } catch (const std::exception& e) {
            error_ = e.what();
          }
        }) {}
  ~SubscriberThread() {
    if (thread_.joinable()) thread_.join();
  }
  std::string join() {
    thread_.join();
    return error_;
  }

 private:
  std::string error_;
  std::thread thread_;
};

TEST_F(Transport, EverySdkPacketTypeCrossesTheDdsLinkByteExact) {
  const core::Registry registry;
  const std::vector<Packet> packets = one_of_each_sdk_type();
  size_t types = 0;
  for (const PacketTypeInfo& t : registry.packet_types())
    if (t.name != kAnyPacketType) ++types;
  ASSERT_EQ(packets.size(), types) << "a packet type of the SDK has no sample here";
  DdsReader reader(0, topic("all"), QosSettings{});
  DdsWriter writer(0, topic("all"), QosSettings{});
  for (int i = 0; i < 500 && writer.matched_subscribers() == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(writer.matched_subscribers(), 1);
  std::vector<std::string> sent;
  for (size_t i = 0; i < packets.size(); ++i) {
    const PacketTypeInfo* type = registry.packet_type(packets[i].type());
    ASSERT_NE(type, nullptr) << packets[i].type();
    const std::string bytes = type->encode(packets[i]);
    writer.write({packets[i].type(), type->layout_version, 1000 + static_cast<std::int64_t>(i), i, i, false}, bytes);
    sent.push_back(bytes);
  }
  for (size_t i = 0; i < packets.size(); ++i) {
    std::optional<transport::ReceivedSample> got = reader.take(20s);
    ASSERT_TRUE(got) << "sample " << i << " (" << packets[i].type() << ") never came";
    EXPECT_EQ(got->header.type_name, packets[i].type());
    EXPECT_EQ(got->header.sequence, i);
    EXPECT_EQ(got->header.timestamp_ns, 1000 + static_cast<std::int64_t>(i));
    EXPECT_EQ(got->payload, sent[i]) << packets[i].type() << ": the bytes changed on the way";
    // And the decoded packet encodes to the very same bytes.
    const PacketTypeInfo* type = registry.packet_type(packets[i].type());
    EXPECT_EQ(type->encode(type->decode(got->payload)), sent[i]) << packets[i].type();
  }
}

TEST_F(Transport, EverySdkPacketTypeRoundTripsThroughPublishAndSubscribe) {
  ScratchDir dir;
  const core::Registry registry;
  for (const Packet& packet : one_of_each_sdk_type()) {
    const std::string name = packet.type();
    const PacketTypeInfo& type = *registry.packet_type(name);
    std::string t = topic(name);
    std::replace(t.begin(), t.end(), '.', '_');  // stereo.geometry: a topic name has no dots
    auto sub = make_stage("stage: transport.subscribe\nparams: {topic: " + t + ", type: " + name + "}\n", dir.path());
    SubscriberThread running(sub);
    auto pub = make_stage("stage: transport.publish\nparams: {topic: " + t + ", type: " + name +
                              ", wait_for_subscribers: 1}\n",
                          dir.path());
    std::vector<std::int64_t> stamps;
    for (std::uint64_t k = 0; k < 3; ++k) {
      pub.push("packets", stamped(type, packet, k, 5000 + 40 * static_cast<std::int64_t>(k)));
      pub.run_frame();
    }
    pub.close();
    EXPECT_EQ(running.join(), "") << name;
    const auto& out = sub.outputs("packets");
    ASSERT_EQ(out.size(), 3u) << name;
    for (std::uint64_t k = 0; k < 3; ++k) {
      EXPECT_EQ(out[k].type(), name);
      EXPECT_EQ(type.encode(out[k]), type.encode(stamped(type, packet, out[k].frame_index(), out[k].timestamp_ns())))
          << name << ": the packet changed on the way";
    }
    const Metrics pm = pub.metrics();
    const Metrics sm = sub.metrics();
    EXPECT_EQ(pm.values.at("sent_count"), 3) << name;
    EXPECT_EQ(sm.values.at("received_count"), 3) << name;
    EXPECT_EQ(sm.values.at("lost_count"), 0) << name;
    EXPECT_EQ(sm.values.at("publishers_lost_count"), 0) << name << ": the publisher ended its stream";
  }
}

// A raw writer beside a harnessed subscriber: what the publisher stage would send, sample by sample.
struct RawPublisher {
  RawPublisher(const std::string& topic, const QosSettings& qos = {}) : writer(0, topic, qos) {}
  void wait_for_subscriber() {
    for (int i = 0; i < 2000 && writer.matched_subscribers() == 0; ++i) std::this_thread::sleep_for(10ms);
    ASSERT_EQ(writer.matched_subscribers(), 1);
  }
  void send(const Packet& p, std::uint64_t sequence, std::string type_name = "") {
    const PacketTypeInfo& type = *registry.packet_type(p.type());
    writer.write({type_name.empty() ? p.type() : type_name, type.layout_version, p.timestamp_ns(), p.frame_index(),
                  sequence, false},
                 type.encode(p));
  }
  void end(std::uint64_t sequence) { writer.write({"", 0, 0, 0, sequence, true}, {}); }
  core::Registry registry;
  DdsWriter writer;
};

// A subscriber harness (`params` besides the topic) running on its own thread, and a raw
// publisher it has matched, on one topic of the test.
struct SubscriberAndPublisher {
  SubscriberAndPublisher(const fs::path& dir, const std::string& topic, const std::string& params,
                         const QosSettings& qos = {})
      : sub(make_stage("stage: transport.subscribe\nparams: {topic: " + topic + ", " + params + "}\n", dir)),
        running(sub),
        pub(topic, qos) {
    pub.wait_for_subscriber();
  }
  // Ends the stream, and returns what the subscriber threw ("" when it ended cleanly).
  std::string end(std::uint64_t sequence) {
    pub.end(sequence);
    pub.writer.wait_for_acks(10s);
    return running.join();
  }
  visionpipe::testing::StageHarness sub;
  SubscriberThread running;
  RawPublisher pub;
};

Packet scalar_at(std::int64_t timestamp_ns) { return Packet::make(Scalar{static_cast<double>(timestamp_ns), "s"}, 0, timestamp_ns); }

TEST_F(Transport, SubscriberCountsGapsInTheSequenceAsLost) {
  ScratchDir dir;
  SubscriberAndPublisher t(dir.path(), topic("t"), "type: scalar");
  // Sequences 0, 1, 3, 6: samples 2, 4 and 5 never came.
  const std::vector<std::uint64_t> sequences = {0, 1, 3, 6};
  for (size_t k = 0; k < sequences.size(); ++k) t.pub.send(scalar_at(100 * static_cast<std::int64_t>(k + 1)), sequences[k]);
  EXPECT_EQ(t.end(7), "");
  const auto& sub = t.sub;
  const Metrics m = sub.metrics();
  EXPECT_EQ(m.values.at("received_count"), 4);
  EXPECT_EQ(m.values.at("lost_count"), 3);
  EXPECT_EQ(m.values.at("publishers_lost_count"), 0);
  const auto out = sub.outputs_as<Scalar>("packets");
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[3]->value, 400);
  EXPECT_EQ(sub.outputs("packets")[3].timestamp_ns(), 400) << "the publisher's timestamp is kept";
}

TEST_F(Transport, PublisherLeavingWithoutEndingIsCountedAndTheStreamEnds) {
  ScratchDir dir;
  auto sub = make_stage("stage: transport.subscribe\nparams: {topic: " + topic("t") + ", type: scalar}\n", dir.path());
  SubscriberThread running(sub);
  {
    RawPublisher pub(topic("t"));
    pub.wait_for_subscriber();
    pub.send(scalar_at(10), 0);
    pub.send(scalar_at(20), 1);
    pub.writer.wait_for_acks(10s);
  }  // the writer is deleted without an end-of-stream sample, as when its process stops early
  EXPECT_EQ(running.join(), "");
  const Metrics m = sub.metrics();
  EXPECT_EQ(m.values.at("received_count"), 2);
  EXPECT_EQ(m.values.at("publishers_lost_count"), 1);
}

TEST_F(Transport, OutOfOrderSamplesAreDroppedAndCounted) {
  ScratchDir dir;
  SubscriberAndPublisher t(dir.path(), topic("t"), "type: scalar");
  t.pub.send(scalar_at(10), 0);
  t.pub.send(scalar_at(30), 1);
  t.pub.send(scalar_at(20), 2);  // not later than 30: a timed source's timestamps strictly increase
  t.pub.send(scalar_at(40), 3);
  EXPECT_EQ(t.end(4), "");
  EXPECT_EQ(t.sub.metrics().values.at("received_count"), 3);
  EXPECT_EQ(t.sub.metrics().values.at("out_of_order_count"), 1);
}

TEST_F(Transport, MissedDeadlinesAreCountedLate) {
  ScratchDir dir;
  QosSettings qos;
  qos.deadline_ms = 20;
  SubscriberAndPublisher t(dir.path(), topic("t"), "type: scalar, deadline_ms: 20", qos);
  t.pub.send(scalar_at(10), 0);
  // At least 15 deadline periods without a sample: a sleep lasts at least as long as asked.
  std::this_thread::sleep_for(300ms);
  t.pub.send(scalar_at(20), 1);
  EXPECT_EQ(t.end(2), "");
  EXPECT_EQ(t.sub.metrics().values.at("received_count"), 2);
  EXPECT_GE(t.sub.metrics().values.at("late_count"), 1);
}

TEST_F(Transport, ASampleOfAnotherTypeIsRefusedNamingBoth) {
  ScratchDir dir;
  SubscriberAndPublisher t(dir.path(), topic("t"), "type: points3d");
  t.pub.send(scalar_at(10), 0);
  const std::string message = t.running.join();
  EXPECT_NE(message.find("carries 'scalar' packets, but this subscriber's type is 'points3d'"), std::string::npos)
      << message;
}

TEST_F(Transport, ALayoutThisBuildCannotReadIsRefused) {
  ScratchDir dir;
  SubscriberAndPublisher t(dir.path(), topic("t"), "type: scalar");
  t.pub.writer.write({"scalar", 99, 10, 0, 0, false}, "whatever");
  const std::string message = t.running.join();
  EXPECT_NE(message.find("in layout 99, this build reads layout 1"), std::string::npos) << message;
}

TEST_F(Transport, NoPublisherWithinTheWaitIsAnErrorNamingTheTopic) {
  ScratchDir dir;
  auto sub = make_stage("stage: transport.subscribe\nparams: {topic: " + topic("nobody") +
                            ", type: scalar, wait_timeout_ms: 200}\n",
                        dir.path());
  SubscriberThread running(sub);
  const std::string message = running.join();
  EXPECT_NE(message.find("no publisher after 200 ms"), std::string::npos) << message;
  EXPECT_NE(message.find(topic("nobody")), std::string::npos) << message;
}

TEST_F(Transport, PublisherWaitingForSubscribersGivesUpNamingTheTopic) {
  ScratchDir dir;
  auto pub = make_stage("stage: transport.publish\nparams: {topic: " + topic("nobody") +
                            ", type: scalar, wait_for_subscribers: 1, wait_timeout_ms: 200}\n",
                        dir.path());
  pub.push("packets", scalar_at(1));
  const std::string message = error_of([&] { pub.run_frame(); });
  EXPECT_NE(message.find("0 of 1 subscribers after 200 ms"), std::string::npos) << message;
}

TEST_F(Transport, BadParametersAreRefusedAtConfigure) {
  ScratchDir dir;
  std::string message = error_of([&] { make_stage("stage: transport.subscribe\nparams: {topic: a, type: points3}\n", dir.path()); });
  EXPECT_NE(message.find("'points3', which is not a packet type"), std::string::npos) << message;
  message = error_of([&] { make_stage("stage: transport.publish\nparams: {topic: 'a b', type: scalar}\n", dir.path()); });
  EXPECT_NE(message.find("a topic name takes letters, digits"), std::string::npos) << message;
  message = error_of([&] { make_stage("stage: transport.publish\nparams: {topic: a, type: scalar, reliability: sure}\n", dir.path()); });
  EXPECT_NE(message.find("reliability"), std::string::npos) << message;
  message = error_of([&] { make_stage("stage: transport.subscribe\nparams: {type: scalar}\n", dir.path()); });
  EXPECT_NE(message.find("topic"), std::string::npos) << message;
}

}  // namespace
