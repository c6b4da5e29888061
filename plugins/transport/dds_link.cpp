#include "dds_link.hpp"

#include <dlfcn.h>

#include <map>
#include <mutex>

#include <dds/dds.h>

#include "packet_sample.h"
#include "visionpipe/error.hpp"

namespace visionpipe::transport {

namespace {

// A DDS return code as an error naming what failed.
dds_return_t check(dds_return_t rc, const std::string& topic, const char* what) {
  if (rc < 0) VP_THROW("DDS: cannot " << what << " for topic '" << topic << "': " << dds_strretcode(rc));
  return rc;
}

// Cyclone DDS gives every thread that calls it (the executor's threads too) a thread-specific
// state whose destructor lives in libddsc. A plugin is unloaded before the process's threads
// end, and with it libddsc, so those destructors would jump into unmapped code: libddsc is made
// resident for the life of the process (RTLD_NODELETE) before the first call into it.
void keep_ddsc_loaded() {
  static const bool pinned = [] {
    Dl_info info{};
    if (::dladdr(reinterpret_cast<const void*>(&dds_create_participant), &info) == 0 || !info.dli_fname) return false;
    return ::dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE) != nullptr;
  }();
  if (!pinned) VP_THROW("DDS: cannot keep libddsc loaded for the life of the process: " << ::dlerror());
}

// One participant per domain per process, deleted with its last user (and with it every entity
// it owns).
class Participant {
 public:
  explicit Participant(int domain_id) {
    keep_ddsc_loaded();
    handle_ = dds_create_participant(static_cast<dds_domainid_t>(domain_id), nullptr, nullptr);
    if (handle_ < 0)
      VP_THROW("DDS: cannot join domain " << domain_id << ": " << dds_strretcode(handle_)
                                          << " (is CYCLONEDDS_URI a readable configuration?)");
  }
  ~Participant() { dds_delete(handle_); }
  dds_entity_t handle() const { return handle_; }

  static std::shared_ptr<Participant> of_domain(int domain_id) {
    static std::mutex mutex;
    static std::map<int, std::weak_ptr<Participant>> participants;
    std::lock_guard lock(mutex);
    if (auto existing = participants[domain_id].lock()) return existing;
    auto created = std::make_shared<Participant>(domain_id);
    participants[domain_id] = created;
    return created;
  }

 private:
  dds_entity_t handle_;
};

struct Qos {
  explicit Qos(const QosSettings& s) : qos(dds_create_qos()) {
    dds_qset_reliability(qos, s.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(s.max_blocking.count()));
    if (s.history_depth > 0)
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, s.history_depth);
    else
      dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    if (s.deadline_ms > 0) dds_qset_deadline(qos, static_cast<dds_duration_t>(s.deadline_ms * 1e6));
  }
  ~Qos() { dds_delete_qos(qos); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  dds_qos_t* qos;
};

dds_entity_t create_topic(const Participant& participant, const std::string& topic) {
  return check(dds_create_topic(participant.handle(), &visionpipe_transport_PacketSample_desc, topic.c_str(), nullptr,
                                nullptr),
               topic, "create the topic");
}

}  // namespace

struct DdsWriter::Impl {
  std::shared_ptr<Participant> participant;
  std::string topic_name;
  dds_entity_t topic = 0;
  dds_entity_t writer = 0;
};

DdsWriter::DdsWriter(int domain_id, const std::string& topic, const QosSettings& qos) : impl_(std::make_unique<Impl>()) {
  impl_->participant = Participant::of_domain(domain_id);
  impl_->topic_name = topic;
  impl_->topic = create_topic(*impl_->participant, topic);
  const Qos q(qos);
  impl_->writer = check(dds_create_writer(impl_->participant->handle(), impl_->topic, q.qos, nullptr), topic,
                        "create a writer");
}

DdsWriter::~DdsWriter() {
  // The writer goes first: readers see it leave (unregistered), then the topic.
  dds_delete(impl_->writer);
  dds_delete(impl_->topic);
}

void DdsWriter::write(const SampleHeader& header, std::string_view payload) {
  visionpipe_transport_PacketSample sample{};
  sample.type_name = const_cast<char*>(header.type_name.c_str());  // only read by dds_write
  sample.layout_version = header.layout_version;
  sample.timestamp_ns = header.timestamp_ns;
  sample.frame_index = header.frame_index;
  sample.sequence_number = header.sequence;
  sample.end_of_stream = header.end_of_stream;
  sample.payload._buffer = reinterpret_cast<uint8_t*>(const_cast<char*>(payload.data()));
  sample.payload._length = static_cast<uint32_t>(payload.size());
  sample.payload._maximum = static_cast<uint32_t>(payload.size());
  sample.payload._release = false;
  check(dds_write(impl_->writer, &sample), impl_->topic_name, "write a sample");
}

int DdsWriter::matched_subscribers() const {
  dds_publication_matched_status_t status{};
  check(dds_get_publication_matched_status(impl_->writer, &status), impl_->topic_name, "read the matched readers");
  return static_cast<int>(status.current_count);
}

int DdsWriter::matched_subscribers_total() const {
  dds_publication_matched_status_t status{};
  check(dds_get_publication_matched_status(impl_->writer, &status), impl_->topic_name, "read the matched readers");
  return static_cast<int>(status.total_count);
}

bool DdsWriter::wait_for_acks(std::chrono::milliseconds timeout) {
  const dds_return_t rc = dds_wait_for_acks(impl_->writer, DDS_MSECS(timeout.count()));
  if (rc == DDS_RETCODE_TIMEOUT) return false;
  check(rc, impl_->topic_name, "wait for acknowledgements");
  return true;
}

struct DdsReader::Impl {
  std::shared_ptr<Participant> participant;
  std::string topic_name;
  dds_entity_t topic = 0;
  dds_entity_t reader = 0;
  dds_entity_t waitset = 0;
  dds_entity_t condition = 0;
};

DdsReader::DdsReader(int domain_id, const std::string& topic, const QosSettings& qos) : impl_(std::make_unique<Impl>()) {
  impl_->participant = Participant::of_domain(domain_id);
  impl_->topic_name = topic;
  impl_->topic = create_topic(*impl_->participant, topic);
  const Qos q(qos);
  impl_->reader = check(dds_create_reader(impl_->participant->handle(), impl_->topic, q.qos, nullptr), topic,
                        "create a reader");
  impl_->waitset = check(dds_create_waitset(impl_->participant->handle()), topic, "create a waitset");
  impl_->condition = check(dds_create_readcondition(impl_->reader, DDS_ANY_STATE), topic, "create a read condition");
  check(dds_waitset_attach(impl_->waitset, impl_->condition, impl_->reader), topic, "attach the read condition");
}

DdsReader::~DdsReader() {
  dds_delete(impl_->waitset);
  dds_delete(impl_->condition);
  dds_delete(impl_->reader);
  dds_delete(impl_->topic);
}

std::optional<ReceivedSample> DdsReader::take(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info{};
    const dds_return_t n = check(dds_take(impl_->reader, samples, &info, 1, 1), impl_->topic_name, "take a sample");
    if (n > 0) {
      std::optional<ReceivedSample> out;
      if (info.valid_data) {  // not an instance-state change (no writers left)
        const auto* s = static_cast<const visionpipe_transport_PacketSample*>(samples[0]);
        out.emplace();
        out->header = {s->type_name ? s->type_name : "", s->layout_version, s->timestamp_ns, s->frame_index,
                       s->sequence_number, s->end_of_stream};
        out->payload.assign(reinterpret_cast<const char*>(s->payload._buffer), s->payload._length);
        out->publisher = info.publication_handle;
      }
      dds_return_loan(impl_->reader, samples, n);
      if (out) return out;
      continue;
    }
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return std::nullopt;
    const dds_return_t woke = dds_waitset_wait(
        impl_->waitset, nullptr, 0, std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
    check(woke, impl_->topic_name, "wait for a sample");
    if (woke == 0) return std::nullopt;
  }
}

int DdsReader::matched_publishers() const {
  dds_subscription_matched_status_t status{};
  check(dds_get_subscription_matched_status(impl_->reader, &status), impl_->topic_name, "read the matched writers");
  return static_cast<int>(status.current_count);
}

int DdsReader::matched_publishers_total() const {
  dds_subscription_matched_status_t status{};
  check(dds_get_subscription_matched_status(impl_->reader, &status), impl_->topic_name, "read the matched writers");
  return static_cast<int>(status.total_count);
}

std::uint64_t DdsReader::deadline_missed_count() const {
  dds_requested_deadline_missed_status_t status{};
  check(dds_get_requested_deadline_missed_status(impl_->reader, &status), impl_->topic_name,
        "read the missed deadlines");
  return status.total_count;
}

}  // namespace visionpipe::transport
