// `visionpipe launch` and `visionpipe validate a.yaml b.yaml` with pipelines that exchange packets
// over DDS (pipelines/transport): the loopback group runs as two processes and the subscriber's
// positions equal what the publisher wrote in process; a group of two and of three processes
// with one killed mid-run: the others report it (publishers_lost_count, subscribers_lost_count,
// launch's status line) and finish with complete files, and launch exits with the worst status;
// a bad group file is refused at file:line before anything starts; publisher and subscriber
// types are checked across files. No timing is asserted: the kill comes after the publisher
// says it has its subscribers, whatever the machine's speed.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "../../core/cli/process.hpp"
#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;
using visionpipe::cli_test::run_with_terminal_stderr;

const fs::path kRepo = VISIONPIPE_SOURCE_DIR;
const fs::path kTransport = kRepo / "pipelines" / "transport";

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json metrics_of(const fs::path& output) { return nlohmann::json::parse(read_file(output / "metrics.json")); }

// Topics of this test process only (parallel tests and other runs of the suite never meet).
std::string topic_prefix() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return "vp_test/" + std::to_string(::getpid()) + "/" + info->name();
}

struct Entry {
  std::string name;
  std::string role;  // "publisher" or "subscriber"
  std::string extra_set = {};  // more of the set: mapping
  std::string extra = {};      // more keys of the entry
};

// A group of the shipped loopback pipelines, on this test's own topics.
fs::path write_group(const fs::path& dir, const std::vector<Entry>& entries) {
  const std::string t = topic_prefix();
  std::ofstream out(dir / "group.yaml");
  out << "group: test\nenvironment: {CYCLONEDDS_URI: \"file://" << (kRepo / "share/transport/loopback.xml").string()
      << "\"}\npipelines:\n";
  for (const Entry& e : entries) {
    out << "  - name: " << e.name << "\n    pipeline: " << (kTransport / ("loopback_" + e.role + ".yaml")).string() << "\n";
    if (e.role == "publisher")
      out << "    set: {send_positions.topic: " << t << "/positions, send_images.topic: " << t << "/images" << e.extra_set
          << "}\n";
    else
      out << "    set: {receive_positions.topic: " << t << "/positions, receive_images.topic: " << t << "/images"
          << e.extra_set << "}\n";
    out << e.extra;
  }
  return dir / "group.yaml";
}

// The rows of a positions CSV, after checking that every row is whole (7 fields).
std::vector<std::string> csv_rows(const fs::path& file) {
  std::vector<std::string> rows;
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("frame_index,timestamp_ns,id,", 0), 0u) << file << ": no header";
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 6) << file << ": a cut row: " << line;
    rows.push_back(line);
  }
  return rows;
}

TEST(Launch, LoopbackGroupRunsTwoProcessesAndTheSubscriberGetsEveryPacket) {
  ScratchDir dir;
  const fs::path group = write_group(dir.path(), {{"subscriber", "subscriber"}, {"publisher", "publisher"}});
  const ProcessResult r = run_process(VISIONPIPE_CLI, {"launch", group.string(), "--output", (dir / "out").string()},
                                      std::chrono::seconds(240));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("[publisher] "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("[subscriber] receive_positions  transport.subscribe      80"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("[launch] subscriber (pid "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("2 pipelines, exit status 0"), std::string::npos) << r.out;
  const std::vector<std::string> sent = csv_rows(dir / "out/publisher/positions_sent.csv");
  const std::vector<std::string> received = csv_rows(dir / "out/subscriber/positions_received.csv");
  EXPECT_EQ(sent.size(), 80u) << "80 frames of one target";
  EXPECT_EQ(received, sent) << "frame, timestamp, id and coordinates arrive as written in process";
  const auto m = metrics_of(dir / "out/subscriber");
  for (const char* node : {"receive_positions", "receive_images"}) {
    EXPECT_EQ(m.at(node).at("received_count").get<double>(), 80) << node;
    EXPECT_EQ(m.at(node).at("lost_count").get<double>(), 0) << node;
    EXPECT_EQ(m.at(node).at("publishers_lost_count").get<double>(), 0) << node;
  }
  EXPECT_EQ(metrics_of(dir / "out/publisher").at("send_images").at("sent_count").get<double>(), 80);
}

// Runs the group with stderr on a terminal; once `victim`'s pid is known and the publisher said
// its subscribers listen (so the run is under way), `victim` is killed with SIGKILL a second later.
ProcessResult launch_and_kill(const fs::path& group, const fs::path& out, const std::string& victim, pid_t& killed) {
  killed = 0;
  return run_with_terminal_stderr(
      VISIONPIPE_CLI, {"launch", group.string(), "--output", out.string()},
      [&](pid_t, const std::string& err) {
        if (killed) return;
        std::smatch m;
        const std::regex pid_line("\\[launch\\] " + victim + ": pid ([0-9]+)");
        if (!std::regex_search(err, m, pid_line)) return;
        // Both topics matched: the publisher's frames are flowing.
        const std::string listening = "/images': ";
        if (err.find(listening) == std::string::npos) return;
        // A second into the 4 s of frames (realtime): mid-run on a machine of any speed that got
        // this far; nothing below depends on how many frames went through before the kill.
        std::this_thread::sleep_for(std::chrono::seconds(1));
        killed = static_cast<pid_t>(std::stol(m[1]));
        ::kill(killed, SIGKILL);
      },
      std::chrono::seconds(240));
}

TEST(Launch, TwoProcessesThePublisherKilledTheSubscriberReportsItAndFinishes) {
  ScratchDir dir;
  // realtime: the 80 frames take 4 s, so the kill lands mid-run on any machine that gets here fast;
  // on a slower one the checks below hold all the same.
  const fs::path group =
      write_group(dir.path(), {{"subscriber", "subscriber"}, {"publisher", "publisher", "", "    realtime: true\n"}});
  pid_t killed = 0;
  const ProcessResult r = launch_and_kill(group, dir / "out", "publisher", killed);
  ASSERT_NE(killed, 0) << r.err;
  EXPECT_EQ(r.exit_code, 128 + SIGKILL) << "the worst status: the killed publisher's\n" << r.out << r.err;
  EXPECT_NE(r.err.find("[launch] publisher (pid " + std::to_string(killed) + ") was killed by SIGKILL"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("[launch] subscriber (pid "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(") finished"), std::string::npos) << "the subscriber ended cleanly\n" << r.err;
  EXPECT_NE(r.err.find("left without ending the stream"), std::string::npos) << r.err;
  const auto m = metrics_of(dir / "out/subscriber");
  for (const char* node : {"receive_positions", "receive_images"})
    EXPECT_EQ(m.at(node).at("publishers_lost_count").get<double>(), 1) << node;
  const std::vector<std::string> rows = csv_rows(dir / "out/subscriber/positions_received.csv");
  EXPECT_EQ(static_cast<double>(rows.size()), m.at("receive_positions").at("received_count").get<double>())
      << "the file holds every packet received";
}

TEST(Launch, ThreeProcessesOneSubscriberKilledThePublisherAndTheOtherFinishComplete) {
  ScratchDir dir;
  const std::string two = ", send_positions.wait_for_subscribers: 2, send_images.wait_for_subscribers: 2";
  const fs::path group = write_group(dir.path(), {{"subscriber_a", "subscriber"},
                                                  {"subscriber_b", "subscriber"},
                                                  {"publisher", "publisher", two, "    realtime: true\n"}});
  pid_t killed = 0;
  const ProcessResult r = launch_and_kill(group, dir / "out", "subscriber_b", killed);
  ASSERT_NE(killed, 0) << r.err;
  EXPECT_EQ(r.exit_code, 128 + SIGKILL) << r.out << r.err;
  EXPECT_NE(r.err.find("[launch] subscriber_b (pid " + std::to_string(killed) + ") was killed by SIGKILL"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("subscriber(s) left before the end of the stream"), std::string::npos) << r.err;
  const auto pub = metrics_of(dir / "out/publisher");
  EXPECT_EQ(pub.at("send_positions").at("subscribers_lost_count").get<double>(), 1);
  EXPECT_EQ(pub.at("send_images").at("subscribers_lost_count").get<double>(), 1);
  // The other subscriber got everything, reliably, and wrote it whole.
  const auto a = metrics_of(dir / "out/subscriber_a");
  EXPECT_EQ(a.at("receive_positions").at("received_count").get<double>(), 80);
  EXPECT_EQ(a.at("receive_positions").at("lost_count").get<double>(), 0);
  EXPECT_EQ(a.at("receive_images").at("received_count").get<double>(), 80);
  EXPECT_EQ(csv_rows(dir / "out/subscriber_a/positions_received.csv"),
            csv_rows(dir / "out/publisher/positions_sent.csv"));
}

TEST(Launch, CtrlCStopsEveryPipelineAndEachWritesItsFiles) {
  ScratchDir dir;
  const fs::path group =
      write_group(dir.path(), {{"subscriber", "subscriber"}, {"publisher", "publisher", "", "    realtime: true\n"}});
  bool interrupted = false;
  const ProcessResult r = run_with_terminal_stderr(
      VISIONPIPE_CLI, {"launch", group.string(), "--output", (dir / "out").string()},
      [&](pid_t launch, const std::string& err) {
        if (interrupted || err.find("/images': ") == std::string::npos) return;
        std::this_thread::sleep_for(std::chrono::seconds(1));  // mid-run (see launch_and_kill)
        interrupted = true;
        ::kill(launch, SIGINT);  // what Ctrl-C in the terminal sends to launch
      },
      std::chrono::seconds(240));
  ASSERT_TRUE(interrupted) << r.err;
  EXPECT_NE(r.err.find("[launch] stopping every pipeline (SIGTERM)"), std::string::npos) << r.err;
  EXPECT_EQ(r.exit_code, 130) << r.out << r.err;
  for (const char* name : {"publisher", "subscriber"})
    EXPECT_NE(r.err.find(std::string("[launch] ") + name + " (pid "), std::string::npos) << name << "\n" << r.err;
  EXPECT_EQ(r.err.find("was killed by"), std::string::npos) << "each stopped by itself\n" << r.err;
  // Both wrote complete files (whole rows, metrics.json) of the frames they finished; how many
  // depends on when each process stopped, and a packet received as the stop came may not have
  // reached the writer.
  const auto m = metrics_of(dir / "out/subscriber");
  EXPECT_LE(static_cast<double>(csv_rows(dir / "out/subscriber/positions_received.csv").size()),
            m.at("receive_positions").at("received_count").get<double>());
  EXPECT_FALSE(csv_rows(dir / "out/publisher/positions_sent.csv").empty());
}

TEST(Launch, ABadGroupFileIsRefusedAtFileLineAndKeyBeforeAnythingStarts) {
  ScratchDir dir;
  std::ofstream(dir / "bad.yaml") << "group: bad\npipelines:\n  - name: a\n    pipeline: nowhere.yaml\n"
                                     "  - name: a\n    pipline: x.yaml\n  - {name: 'b c', pipeline: "
                                  << (kTransport / "loopback_publisher.yaml").string() << ", frames: many}\n";
  const ProcessResult r = run_process(VISIONPIPE_CLI, {"launch", (dir / "bad.yaml").string()});
  EXPECT_EQ(r.exit_code, 1);
  const std::string file = (dir / "bad.yaml").string();
  EXPECT_NE(r.out.find(file + ":4:15: error: key 'pipeline': pipeline file"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(file + ":5:11: error: key 'name': name 'a' is used twice"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(file + ":6:5: error: key 'pipline': unknown key 'pipline'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("did you mean pipeline?"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("name 'b c' must be letters"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'frames' must be a whole number, got 'many'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not launched"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("[launch] "), std::string::npos) << "nothing was started\n" << r.err;

  std::ofstream(dir / "syntax.yaml") << "pipelines: [\n";
  const ProcessResult s = run_process(VISIONPIPE_CLI, {"launch", (dir / "syntax.yaml").string()});
  EXPECT_EQ(s.exit_code, 1);
  EXPECT_NE(s.out.find((dir / "syntax.yaml").string() + ":"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("invalid YAML"), std::string::npos) << s.out;
}

TEST(Launch, AnInvalidPipelineOrTopicMismatchStartsNothing) {
  ScratchDir dir;
  // The subscriber takes images on the positions topic: each file is valid, together they are not.
  const fs::path group = write_group(
      dir.path(), {{"subscriber", "subscriber", ", receive_positions.type: image, positions.points: stats.metrics"},
                   {"publisher", "publisher"}});
  const ProcessResult r = run_process(VISIONPIPE_CLI, {"launch", group.string(), "--output", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("not launched"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out/publisher/metrics.json")) << "nothing ran";
}

TEST(Validate, PublisherAndSubscriberTypesAreCheckedAcrossFiles) {
  ScratchDir dir;
  const std::string pub = (kTransport / "loopback_publisher.yaml").string();
  const std::string sub = (kTransport / "loopback_subscriber.yaml").string();
  const ProcessResult ok = run_process(VISIONPIPE_CLI, {"validate", pub, sub});
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("2 pipelines together: ok, topics agree"), std::string::npos) << ok.out;

  // The subscriber reads the images topic as points3d (and feeds no image stage with it): each
  // file is valid, together they are not, an error at the subscriber's node naming both types.
  std::ofstream(dir / "sub.yaml") << "extends: " << sub << "\nremove: [stats, image_statistics]\nnodes:\n"
                                  << "  - {id: receive_images, params: {type: points3d}}\n";
  const ProcessResult alone = run_process(VISIONPIPE_CLI, {"validate", (dir / "sub.yaml").string()});
  ASSERT_EQ(alone.exit_code, 0) << alone.out << alone.err;
  const ProcessResult bad = run_process(VISIONPIPE_CLI, {"validate", pub, (dir / "sub.yaml").string()});
  EXPECT_EQ(bad.exit_code, 1) << bad.out << bad.err;
  EXPECT_NE(bad.out.find("node 'receive_images' subscribes to topic 'loopback/images' as 'points3d', but node "
                         "'send_images'"),
            std::string::npos)
      << bad.out;
  EXPECT_NE(bad.out.find("publishes it as 'image'"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("[topic]"), std::string::npos) << bad.out;
}

TEST(Validate, APortTypedByAParameterIsCheckedLikeAnyPort) {
  ScratchDir dir;
  const std::string sub = (kTransport / "loopback_subscriber.yaml").string();
  // A subscriber of images feeding the positions writer: a type mismatch at the connection.
  ProcessResult r = run_process(VISIONPIPE_CLI, {"validate", sub, "--set", "receive_positions.type=image"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("input 'points' takes 'points3d', but receive_positions.packets produces 'image'"),
            std::string::npos)
      << r.out;
  // A type nobody registers: at the parameter, with the nearest name.
  r = run_process(VISIONPIPE_CLI, {"validate", sub, "--set", "receive_positions.type=points3"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("key 'type': parameter 'type' (the packet type of port 'packets') is 'points3', which is not a "
                       "packet type"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("did you mean points3d?"), std::string::npos) << r.out;
}

}  // namespace
