// The "test" plugin: stages for testing the executor and the harness. Built into
// <build>/test-plugins, never into the real plugin folder, and never installed.
//
// Every stage counts its lifecycle calls and reports them as metrics open_calls, process_calls,
// close_calls (metrics() is called after close(), so close_calls = 1 proves close ran).
//
//   test.counter        source of test.number: start + step * k for k = 0 .. count-1, then
//                       end of stream. Frame timestamps are k * timestamp_step_ms.
//   test.add            sum = a + b (two test.number inputs); throws if a and b are not of the
//                       frame being processed.
//   test.scale          out = factor * in, or factor * (running sum of in) when accumulate: a
//                       stateful stage whose output depends on seeing every frame in order.
//                       factor is reconfigurable (runtime profiles); metrics reconfigure_calls.
//   test.readings       source of scalar readings: `values`, one per frame, then end of stream;
//                       optional sleep_ms per call (a slow sensor).
//   test.sleep          forwards its test.number input after sleeping ms (+ a per-frame
//                       pseudo-random 0..jitter_ms) per frame: parallelism and reordering tests.
//   test.meet           forwards its test.number input once `parties` test.meet stages of its
//                       group are in process() at once for the same key (frame + key_offset):
//                       parallelism tests that time nothing; metrics met, missed.
//   test.record         sink for any packet type: remembers the frames (and test.number values) it
//                       saw; metrics frames_count, first_frame, last_frame, value_sum,
//                       order_violations, sequence_hash; with write_file it writes "frame value"
//                       lines to `file` on close. Optional sleep_ms makes it a slow sink; with
//                       end_run_at it ends the run (ProcessContext::end_run) at that frame.
//   test.fail           forwards test.number; throws at frame at_frame, in its constructor, open,
//                       close or metrics, with a visionpipe::Error, a std::runtime_error, a
//                       cv::Exception (CV_Assert), a std::invalid_argument, a std::bad_alloc or a
//                       non-exception (`error`); with undeclared_metric its metrics() reports a
//                       key its contract does not declare.
//   test.image_source   source of width x height images (value = frame % 256) for count frames;
//                       with count_live it counts live image payloads: metrics max_live_images,
//                       live_images (at metrics time).
//   test.order_check    sink for any packet: throws if a frame index is not larger than the last.
//   test.params         sink for any packet with a required parameter, an enum and a cross-check
//                       (low <= high): for parameter-error tests; metrics low, high.
//
// Minimal pipeline:
//   - id: numbers
//     stage: test.counter
//     params: {count: 5}
//   - id: sink
//     stage: test.record
//     inputs: {in: numbers.value}
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "test_number.hpp"

namespace visionpipe_test {

using namespace visionpipe;

// The metrics every CountingStage reports, declared on top of `c`.
inline Contract with_lifecycle_metrics(Contract c) {
  return c.metric("open_calls", "count", MetricGoal::kNone, "open() calls")
      .metric("process_calls", "count", MetricGoal::kNone, "process() calls")
      .metric("close_calls", "count", MetricGoal::kNone, "close() calls");
}

// Counts lifecycle calls; stages add their own metrics in more_metrics() (and declare them with
// with_lifecycle_metrics()).
class CountingStage : public Stage {
 public:
  void open(const OpenContext& ctx) override;
  void close() override;
  Metrics metrics() const final;

 protected:
  virtual void more_metrics(Metrics&) const {}
  std::uint64_t process_calls_ = 0;

 private:
  std::uint64_t open_calls_ = 0;
  std::uint64_t close_calls_ = 0;
};

class Counter final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.counter";
  static constexpr std::string_view kSummary = "source of test.number values start + step * k";
  static constexpr OutputPort<TestNumber> kValue{"value", "the k-th number"};
  struct Params {
    int count = 10;
    double start = 0.0;
    double step = 1.0;
    double sleep_ms = 0.0;
    double timestamp_step_ms = 1.0;
    static void declare(ParamBinder<Params>& b);
  };
  static Contract contract() { return with_lifecycle_metrics(Contract{}.output(kValue)); }
  explicit Counter(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  int emitted_ = 0;
};

class Add final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.add";
  static constexpr std::string_view kSummary = "sum of two test.number inputs of one frame";
  static constexpr InputPort<TestNumber> kA{"a", "first term"};
  static constexpr InputPort<TestNumber> kB{"b", "second term"};
  static constexpr OutputPort<TestNumber> kSum{"sum", "a + b"};
  struct Params {
    static void declare(ParamBinder<Params>&) {}
  };
  static Contract contract() { return with_lifecycle_metrics(Contract{}.input(kA).input(kB).output(kSum)); }
  explicit Add(const Params&) {}
  void process(ProcessContext& ctx) override;
};

class Scale final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.scale";
  static constexpr std::string_view kSummary = "factor * input, or factor * running sum";
  static constexpr InputPort<TestNumber> kIn{"in", "a number"};
  static constexpr OutputPort<TestNumber> kOut{"out", "the scaled number"};
  struct Params {
    double factor = 2.0;
    bool accumulate = false;
    static void declare(ParamBinder<Params>& b);
  };
  static Contract contract() {
    return with_lifecycle_metrics(Contract{}.input(kIn).output(kOut))
        .metric("reconfigure_calls", "count", MetricGoal::kNone, "reconfigure() calls");
  }
  explicit Scale(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reconfigure(const OpenContext& ctx, const Params& p);

 private:
  void more_metrics(Metrics& m) const override;
  Params p_;
  double running_sum_ = 0.0;
  std::uint64_t reconfigure_calls_ = 0;
};

class Readings final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.readings";
  static constexpr std::string_view kSummary = "source of scalar readings, one per frame";
  static constexpr OutputPort<Scalar> kValue{"value", "the frame's reading"};
  struct Params {
    std::vector<double> values;
    double sleep_ms = 0.0;
    static void declare(ParamBinder<Params>& b);
  };
  static Contract contract() { return with_lifecycle_metrics(Contract{}.output(kValue)); }
  explicit Readings(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

class Sleep final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.sleep";
  static constexpr std::string_view kSummary = "forwards a test.number after sleeping";
  static constexpr InputPort<TestNumber> kIn{"in", "a number"};
  static constexpr OutputPort<TestNumber> kOut{"out", "the same packet"};
  struct Params {
    double ms = 10.0;
    double jitter_ms = 0.0;
    static void declare(ParamBinder<Params>& b);
  };
  static Contract contract() { return with_lifecycle_metrics(Contract{}.input(kIn).output(kOut)); }
  explicit Sleep(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

// Waits in process() until `parties` test.meet stages of its group are in process() at once for the
// same key (frame index + key_offset), or timeout_ms: a test that stages really run at the same
// time, without timing anything. Only frames from_frame .. to_frame (-1: no end) meet; the others
// pass straight through. Metrics: met (frames on which the meeting happened), missed (timeouts).
class Meet final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.meet";
  static constexpr std::string_view kSummary = "forwards a test.number once its group met in process()";
  static constexpr InputPort<TestNumber> kIn{"in", "a number"};
  static constexpr OutputPort<TestNumber> kOut{"out", "the same packet"};
  struct Params {
    std::string group = "meet";
    int parties = 2;
    int key_offset = 0;
    int from_frame = 0;
    int to_frame = -1;
    double timeout_ms = 5000.0;
    static void declare(ParamBinder<Params>& b);
  };
  static Contract contract() {
    return with_lifecycle_metrics(Contract{}.input(kIn).output(kOut))
        .metric("met", "count", MetricGoal::kNone, "frames on which the partner was in process() too")
        .metric("missed", "count", MetricGoal::kLower, "frames on which the partner never came (timed out)");
  }
  explicit Meet(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  void more_metrics(Metrics& m) const override;
  Params p_;
  std::uint64_t met_ = 0, missed_ = 0;
};

class Record final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.record";
  static constexpr std::string_view kSummary = "remembers the frames and values it saw";
  static constexpr AnyInputPort kIn{"in", "any packet"};
  struct Params {
    bool write_file = false;
    std::string file = "record.txt";
    double sleep_ms = 0.0;
    int end_run_at = -1;
    static void declare(ParamBinder<Params>& b);
  };
  static Contract contract() {
    return with_lifecycle_metrics(Contract{}.input(kIn)
        .metric("frames_count", "count", MetricGoal::kNone, "packets seen")
        .metric("first_frame", "", MetricGoal::kNone, "first frame index seen, -1 when none")
        .metric("last_frame", "", MetricGoal::kNone, "last frame index seen, -1 when none")
        .metric("value_sum", "", MetricGoal::kNone, "sum of the test.number values")
        .metric("order_violations", "count", MetricGoal::kLower, "frames that did not come after the previous one")
        .metric("sequence_hash", "", MetricGoal::kNone, "FNV-1a hash of the (frame, value) sequence"));
  }
  explicit Record(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void close() override;

 private:
  void more_metrics(Metrics& m) const override;
  struct Entry {
    std::uint64_t frame;
    double value;
  };
  Params p_;
  std::vector<Entry> seen_;
  std::uint64_t order_violations_ = 0;
};

class Fail final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.fail";
  static constexpr std::string_view kSummary = "forwards test.number; fails where told to";
  static constexpr InputPort<TestNumber> kIn{"in", "a number"};
  static constexpr OutputPort<TestNumber> kOut{"out", "the same packet"};
  struct Params {
    int at_frame = -1;
    bool in_construct = false;
    bool in_open = false;
    bool in_close = false;
    bool in_metrics = false;
    bool undeclared_metric = false;
    std::string error = "visionpipe";
    static void declare(ParamBinder<Params>& b);
  };
  static Contract contract() {
    return with_lifecycle_metrics(Contract{}.input(kIn).output(kOut)
        .metric("last_frame", "", MetricGoal::kNone, "last frame index processed, -1 when none"));
  }
  explicit Fail(const Params& p);
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;

 private:
  void more_metrics(Metrics& m) const override;
  [[noreturn]] void fail(const std::string& where) const;
  Params p_;
  std::int64_t last_frame_ = -1;
};

class ImageSource final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.image_source";
  static constexpr std::string_view kSummary = "source of synthetic images, optionally counted";
  static constexpr OutputPort<Image> kImage{"image", "a width x height 8-bit image"};
  struct Params {
    int width = 64;
    int height = 48;
    int channels = 1;
    int count = 10;
    double sleep_ms = 0.0;
    bool count_live = false;
    static void declare(ParamBinder<Params>& b);
  };
  static Contract contract() {
    return with_lifecycle_metrics(Contract{}.output(kImage)
        .metric("max_live_images", "count", MetricGoal::kNone, "most image payloads alive at once (count_live)")
        .metric("live_images", "count", MetricGoal::kNone, "image payloads alive at metrics time (count_live)"));
  }
  explicit ImageSource(const Params& p) : p_(p), live_(std::make_shared<std::atomic<int>>(0)) {}
  void process(ProcessContext& ctx) override;

 private:
  void more_metrics(Metrics& m) const override;
  Params p_;
  int emitted_ = 0;
  std::shared_ptr<std::atomic<int>> live_;  // shared with the deleters of emitted images
  int max_live_ = 0;
};

class OrderCheck final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.order_check";
  static constexpr std::string_view kSummary = "throws if frames arrive out of order";
  static constexpr AnyInputPort kIn{"in", "any packet"};
  struct Params {
    static void declare(ParamBinder<Params>&) {}
  };
  static Contract contract() { return with_lifecycle_metrics(Contract{}.input(kIn)); }
  explicit OrderCheck(const Params&) {}
  void process(ProcessContext& ctx) override;

 private:
  std::int64_t last_frame_ = -1;
};

class ParamsProbe final : public CountingStage {
 public:
  static constexpr std::string_view kName = "test.params";
  static constexpr std::string_view kSummary = "parameter-error fixture: required, enum, cross-check";
  static constexpr AnyInputPort kIn{"in", "any packet"};
  struct Params {
    std::string label;
    int low = 0;
    int high = 10;
    std::string mode = "fast";
    static void declare(ParamBinder<Params>& b);
  };
  static Contract contract() {
    return with_lifecycle_metrics(Contract{}.input(kIn)
        .metric("low", "", MetricGoal::kNone, "the low parameter")
        .metric("high", "", MetricGoal::kNone, "the high parameter"));
  }
  explicit ParamsProbe(const Params& p) : p_(p) {}
  void process(ProcessContext&) override { ++process_calls_; }

 private:
  void more_metrics(Metrics& m) const override;
  Params p_;
};

}  // namespace visionpipe_test
