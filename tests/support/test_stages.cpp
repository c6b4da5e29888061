#include "test_stages.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

namespace visionpipe_test {

namespace {

void sleep_ms(double ms) {
  if (ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(ms));
}

// Deterministic per-frame pseudo-random number in [0, 1) (splitmix64).
double frame_noise(std::uint64_t frame) {
  std::uint64_t z = frame + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

// --- CountingStage ---------------------------------------------------------------------------

void CountingStage::open(const OpenContext&) { ++open_calls_; }
void CountingStage::close() { ++close_calls_; }

Metrics CountingStage::metrics() const {
  Metrics m;
  m.values["open_calls"] = static_cast<double>(open_calls_);
  m.values["process_calls"] = static_cast<double>(process_calls_);
  m.values["close_calls"] = static_cast<double>(close_calls_);
  more_metrics(m);
  return m;
}

// --- test.counter ----------------------------------------------------------------------------

void Counter::Params::declare(ParamBinder<Params>& b) {
  b.field("count", &Params::count, "number of values before the end of the stream").min(0);
  b.field("start", &Params::start, "first value");
  b.field("step", &Params::step, "difference between consecutive values");
  b.field("sleep_ms", &Params::sleep_ms, "time spent per frame").min(0).unit("ms");
  b.field("timestamp_step_ms", &Params::timestamp_step_ms, "frame period of the timestamps")
      .min(0)
      .unit("ms");
}

void Counter::process(ProcessContext& ctx) {
  ++process_calls_;
  if (emitted_ >= p_.count) {
    ctx.end_of_stream();
    return;
  }
  sleep_ms(p_.sleep_ms);
  ctx.set_timestamp_ns(static_cast<std::int64_t>(emitted_ * p_.timestamp_step_ms * 1e6));
  ctx.put(kValue, TestNumber{p_.start + p_.step * emitted_});
  ++emitted_;
}

// --- test.add --------------------------------------------------------------------------------

void Add::process(ProcessContext& ctx) {
  ++process_calls_;
  const Packet* a = ctx.input(kA.name);
  const Packet* b = ctx.input(kB.name);
  if (a->frame_index() != ctx.frame_index() || b->frame_index() != ctx.frame_index())
    VP_THROW("test.add got inputs of frames " << a->frame_index() << " and " << b->frame_index()
                                              << " while processing frame " << ctx.frame_index());
  ctx.put(kSum, TestNumber{a->as<TestNumber>()->value + b->as<TestNumber>()->value});
}

// --- test.scale ------------------------------------------------------------------------------

void Scale::Params::declare(ParamBinder<Params>& b) {
  b.field("factor", &Params::factor, "multiplier").range(-1e6, 1e6).reconfigurable();
  b.field("accumulate", &Params::accumulate, "scale the running sum of the inputs instead");
}

void Scale::reconfigure(const OpenContext&, const Params& p) {
  p_ = p;
  ++reconfigure_calls_;
}

void Scale::more_metrics(Metrics& m) const { m.values["reconfigure_calls"] = static_cast<double>(reconfigure_calls_); }

// --- test.readings ---------------------------------------------------------------------------

void Readings::Params::declare(ParamBinder<Params>& b) {
  b.field("values", &Params::values, "the readings, one per frame");
  b.field("sleep_ms", &Params::sleep_ms, "time spent per call (a slow sensor)").min(0).unit("ms");
}

void Readings::process(ProcessContext& ctx) {
  ++process_calls_;
  sleep_ms(p_.sleep_ms);
  const std::uint64_t k = ctx.frame_index();
  if (k >= p_.values.size()) {
    ctx.end_of_stream();
    return;
  }
  ctx.put(kValue, Scalar{p_.values[k], "bar"});
}

void Scale::process(ProcessContext& ctx) {
  ++process_calls_;
  const double in = ctx.require(kIn).value;
  running_sum_ += in;
  ctx.put(kOut, TestNumber{p_.factor * (p_.accumulate ? running_sum_ : in)});
}

// --- test.sleep ------------------------------------------------------------------------------

void Sleep::Params::declare(ParamBinder<Params>& b) {
  b.field("ms", &Params::ms, "time spent per frame").min(0).unit("ms");
  b.field("jitter_ms", &Params::jitter_ms, "extra pseudo-random time per frame, up to this")
      .min(0)
      .unit("ms");
}

void Sleep::process(ProcessContext& ctx) {
  ++process_calls_;
  sleep_ms(p_.ms + p_.jitter_ms * frame_noise(ctx.frame_index()));
  ctx.emit(kOut.name, *ctx.input(kIn.name));
}

// --- test.meet -------------------------------------------------------------------------------

namespace {

// Who is in Meet::process() now, per (group, key). An entry lives while someone waits in it, so a
// later run (new stage objects) starts from nothing.
struct MeetingPoints {
  struct Slot {
    int present = 0;
    bool met = false;
  };
  std::mutex mutex;
  std::condition_variable changed;
  std::map<std::pair<std::string, std::int64_t>, Slot> slots;
};

MeetingPoints& meeting_points() {
  static MeetingPoints points;
  return points;
}

}  // namespace

void Meet::Params::declare(ParamBinder<Params>& b) {
  b.field("group", &Params::group, "stages that meet share a group name");
  b.field("parties", &Params::parties, "how many stages must be in process() at once").min(1);
  b.field("key_offset", &Params::key_offset, "added to the frame index: the key stages meet on");
  b.field("from_frame", &Params::from_frame, "first frame that meets").min(0);
  b.field("to_frame", &Params::to_frame, "last frame that meets; -1 = no end").min(-1);
  b.field("timeout_ms", &Params::timeout_ms, "how long to wait for the others").min(0).unit("ms");
}

void Meet::process(ProcessContext& ctx) {
  ++process_calls_;
  const auto frame = static_cast<std::int64_t>(ctx.frame_index());
  if (frame >= p_.from_frame && (p_.to_frame < 0 || frame <= p_.to_frame)) {
    MeetingPoints& points = meeting_points();
    std::unique_lock lock(points.mutex);
    const auto key = std::make_pair(p_.group, frame + p_.key_offset);
    MeetingPoints::Slot& slot = points.slots[key];  // std::map: stays valid until erased
    if (++slot.present >= p_.parties) {
      slot.met = true;
      points.changed.notify_all();
    }
    const bool met = points.changed.wait_for(lock, std::chrono::duration<double, std::milli>(p_.timeout_ms),
                                             [&] { return slot.met; });
    if (--slot.present == 0) points.slots.erase(key);
    ++(met ? met_ : missed_);
  }
  ctx.emit(kOut.name, *ctx.input(kIn.name));
}

void Meet::more_metrics(Metrics& m) const {
  m.values["met"] = static_cast<double>(met_);
  m.values["missed"] = static_cast<double>(missed_);
}

// --- test.record -----------------------------------------------------------------------------

void Record::Params::declare(ParamBinder<Params>& b) {
  b.field("write_file", &Params::write_file, "write the frames and values to `file` on close");
  b.field("file", &Params::file, "where to write them").output_path();
  b.field("sleep_ms", &Params::sleep_ms, "time spent per frame (a slow sink)").min(0).unit("ms");
  b.field("end_run_at", &Params::end_run_at, "frame index at which it ends the run (-1: never)").min(-1);
}

void Record::process(ProcessContext& ctx) {
  ++process_calls_;
  sleep_ms(p_.sleep_ms);
  const Packet& in = *ctx.input(kIn.name);
  if (!seen_.empty() && in.frame_index() <= seen_.back().frame) ++order_violations_;
  const double value = in.holds<TestNumber>() ? in.as<TestNumber>()->value
                                              : std::numeric_limits<double>::quiet_NaN();
  seen_.push_back({in.frame_index(), value});
  if (p_.end_run_at >= 0 && in.frame_index() >= static_cast<std::uint64_t>(p_.end_run_at)) ctx.end_run();
}

void Record::close() {
  CountingStage::close();
  if (!p_.write_file) return;
  std::ostringstream os;
  os.precision(17);
  for (const Entry& e : seen_) os << e.frame << ' ' << e.value << '\n';
  write_file_atomically(p_.file, os.str());
}

void Record::more_metrics(Metrics& m) const {
  double sum = 0;
  // FNV-1a over (frame, value) pairs, 32 bits so that the double holds it exactly.
  std::uint32_t hash = 2166136261u;
  auto mix = [&hash](std::uint64_t word) {
    for (int i = 0; i < 8; ++i) {
      hash ^= static_cast<std::uint32_t>((word >> (8 * i)) & 0xff);
      hash *= 16777619u;
    }
  };
  for (const Entry& e : seen_) {
    if (!std::isnan(e.value)) sum += e.value;
    mix(e.frame);
    mix(static_cast<std::uint64_t>(std::llround(e.value * 1000.0)));
  }
  m.values["frames_count"] = static_cast<double>(seen_.size());
  m.values["first_frame"] = seen_.empty() ? -1.0 : static_cast<double>(seen_.front().frame);
  m.values["last_frame"] = seen_.empty() ? -1.0 : static_cast<double>(seen_.back().frame);
  m.values["value_sum"] = sum;
  m.values["order_violations"] = static_cast<double>(order_violations_);
  m.values["sequence_hash"] = static_cast<double>(hash);
}

// --- test.fail -------------------------------------------------------------------------------

void Fail::Params::declare(ParamBinder<Params>& b) {
  b.field("at_frame", &Params::at_frame, "frame whose process() throws; -1 = none").min(-1);
  b.field("in_construct", &Params::in_construct, "the constructor throws");
  b.field("in_open", &Params::in_open, "open() throws");
  b.field("in_close", &Params::in_close, "close() throws");
  b.field("in_metrics", &Params::in_metrics, "metrics() throws");
  b.field("undeclared_metric", &Params::undeclared_metric, "metrics() reports a key the contract does not declare");
  b.field("error", &Params::error, "what is thrown")
      .choices({"visionpipe", "std", "cv", "invalid_argument", "bad_alloc", "other"});
}

Fail::Fail(const Params& p) : p_(p) {
  if (p_.in_construct) fail("in construct");
}

void Fail::fail(const std::string& where) const {
  const std::string message = "planned failure " + where;
  if (p_.error == "std") throw std::runtime_error(message);
  if (p_.error == "invalid_argument") throw std::invalid_argument(message);
  if (p_.error == "bad_alloc") throw std::bad_alloc();
  // What CV_Assert throws, with the failed condition as its err text.
  if (p_.error == "cv") CV_Error(cv::Error::StsAssert, message);
  if (p_.error == "other") throw 42;  // NOLINT: the executor must survive non-exceptions too
  VP_THROW(message);
}

void Fail::open(const OpenContext& ctx) {
  CountingStage::open(ctx);
  if (p_.in_open) fail("in open");
}

void Fail::process(ProcessContext& ctx) {
  ++process_calls_;
  last_frame_ = static_cast<std::int64_t>(ctx.frame_index());
  if (p_.at_frame >= 0 && ctx.frame_index() == static_cast<std::uint64_t>(p_.at_frame))
    fail("at frame " + std::to_string(ctx.frame_index()));
  ctx.emit(kOut.name, *ctx.input(kIn.name));
}

void Fail::close() {
  CountingStage::close();
  if (p_.in_close) fail("in close");
}

void Fail::more_metrics(Metrics& m) const {
  if (p_.in_metrics) fail("in metrics");
  m.values["last_frame"] = static_cast<double>(last_frame_);
  if (p_.undeclared_metric) m.values["undeclared_value"] = 1.0;
}

// --- test.image_source -----------------------------------------------------------------------

void ImageSource::Params::declare(ParamBinder<Params>& b) {
  b.field("width", &Params::width, "image width").range(1, 16384).unit("px");
  b.field("height", &Params::height, "image height").range(1, 16384).unit("px");
  b.field("channels", &Params::channels, "1 (grey) or 3 (BGR)").range(1, 4);
  b.field("count", &Params::count, "number of images before the end of the stream").min(0);
  b.field("sleep_ms", &Params::sleep_ms, "time spent per frame").min(0).unit("ms");
  b.field("count_live", &Params::count_live, "count image payloads still alive (metrics)");
}

void ImageSource::process(ProcessContext& ctx) {
  ++process_calls_;
  if (emitted_ >= p_.count) {
    ctx.end_of_stream();
    return;
  }
  sleep_ms(p_.sleep_ms);
  auto* image = new Image{cv::Mat(p_.height, p_.width, CV_8UC(p_.channels),
                                  cv::Scalar::all(ctx.frame_index() % 256)),
                          "test"};
  std::shared_ptr<const Image> shared;
  if (p_.count_live) {
    const int live = live_->fetch_add(1) + 1;
    if (live > max_live_) max_live_ = live;
    shared.reset(image, [counter = live_](const Image* img) {
      counter->fetch_sub(1);
      delete img;
    });
  } else {
    shared.reset(image);
  }
  ctx.put_shared(kImage, std::move(shared));
  ++emitted_;
}

void ImageSource::more_metrics(Metrics& m) const {
  if (!p_.count_live) return;
  m.values["max_live_images"] = max_live_;
  m.values["live_images"] = live_->load();
}

// --- test.order_check ------------------------------------------------------------------------

void OrderCheck::process(ProcessContext& ctx) {
  ++process_calls_;
  const auto frame = static_cast<std::int64_t>(ctx.input(kIn.name)->frame_index());
  if (frame <= last_frame_)
    VP_THROW("frame " << frame << " arrived after frame " << last_frame_);
  if (static_cast<std::uint64_t>(frame) != ctx.frame_index())
    VP_THROW("the input packet is of frame " << frame << ", the context says frame " << ctx.frame_index());
  last_frame_ = frame;
}

// --- test.params -----------------------------------------------------------------------------

void ParamsProbe::Params::declare(ParamBinder<Params>& b) {
  b.field("label", &Params::label, "any text; must be set").required();
  b.field("low", &Params::low, "lower bound").range(0, 100);
  b.field("high", &Params::high, "upper bound").range(0, 100);
  b.field("mode", &Params::mode, "speed").choices({"fast", "exact"});
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.low > p.high)
      issues.push_back({"low", "low (" + std::to_string(p.low) + ") must not exceed high (" +
                                   std::to_string(p.high) + ")"});
  });
}

void ParamsProbe::more_metrics(Metrics& m) const {
  m.values["low"] = p_.low;
  m.values["high"] = p_.high;
}

}  // namespace visionpipe_test
