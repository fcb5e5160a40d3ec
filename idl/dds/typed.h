#pragma once
// Typed readers and writers of KVP's topics over the C API.
//
//   auto p = kvp::dds::Participant::create({.domain_id = 7}).value();
//   auto w = kvp::dds::Writer<kvp::msg::Plan>::create(p).value();
//   auto r = kvp::dds::Reader<kvp::msg::Plan>::create(p).value();
//   w.write(plan);                      // validated first; an invalid sample is not sent
//   for (auto& s : r.take().value()) use(s.data);
//
// A Reader validates every received sample (idl/msg/validate.h): an invalid one is dropped,
// counted in rejected() and logged with its reason. The Participant must outlive its readers
// and writers. Thread safety: take/write may be called from several threads (Cyclone locks);
// moving or destroying an object while it is used is a race.

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "idl/dds/entity.h"
#include "idl/dds/error.h"
#include "idl/dds/participant.h"
#include "idl/msg/topics.h"
#include "idl/msg/validate.h"

namespace kvp::dds {

/// Metadata of a received sample.
struct SampleInfo {
  bool valid_data = true;  // false: an instance-state change only (disposed, no writers)
  dds_instance_state_t instance_state = DDS_IST_ALIVE;
  dds_time_t source_timestamp = 0;
  dds_instance_handle_t publication_handle = 0;
};

template <class M>
struct Sample {
  M data;  // with valid_data false only the key fields are set
  SampleInfo info;
};

// The topic always gets its default profile: Cyclone refuses a second topic of the same name in
// a participant with another QoS, and a reader and a writer of one process may differ (a reader
// that requests no liveliness lease beside a writer that offers one).
template <class M>
Result<Entity> create_topic(const Participant& participant) {
  using T = msg::Topic<M>;
  const Qos qos = make_qos(T::qos());
  auto topic = check_entity(
      dds_create_topic(participant.handle(), &T::descriptor(), T::kName, qos.get(), nullptr),
      std::string("dds_create_topic ") + T::kName);
  if (!topic) return std::unexpected(topic.error());
  return Entity(*topic);
}

template <class M>
class Writer {
 public:
  using C = typename msg::Topic<M>::C;

  /// Creates a writer with the topic's QoS profile (or `profile` when given).
  static Result<Writer> create(const Participant& participant,
                               const QosProfile& profile = msg::Topic<M>::qos()) {
    Writer w;
    Qos qos = make_qos(profile);
    auto topic = create_topic<M>(participant);
    if (!topic) return std::unexpected(topic.error());
    w.topic_ = std::move(*topic);
    auto writer =
        check_entity(dds_create_writer(participant.handle(), w.topic_.get(), qos.get(), nullptr),
                     std::string("dds_create_writer ") + msg::Topic<M>::kName);
    if (!writer) return std::unexpected(writer.error());
    w.writer_ = Entity(*writer);
    return w;
  }

  /// Validates and writes a sample.
  Result<void> write(const M& sample) {
    if (auto ok = msg::validate(sample); !ok) {
      return std::unexpected(Error{DDS_RETCODE_BAD_PARAMETER, "invalid sample: " + ok.error()});
    }
    return write_unchecked(sample);
  }

  /// Writes without validation: for tests of the receiving side's validation only.
  Result<void> write_unchecked(const M& sample) {
    return with_c(
        sample, [&](const C& c) { return dds_write(writer_.get(), &c); }, "dds_write");
  }

  /// Disposes the instance of the sample's key (readers see NOT_ALIVE_DISPOSED).
  Result<void> dispose(const M& sample) {
    return with_c(
        sample, [&](const C& c) { return dds_dispose(writer_.get(), &c); }, "dds_dispose");
  }

  /// Unregisters the instance of the sample's key: the writer forgets it (frees its history).
  Result<void> unregister(const M& sample) {
    return with_c(
        sample, [&](const C& c) { return dds_unregister_instance(writer_.get(), &c); },
        "dds_unregister_instance");
  }

  /// Number of matched readers now.
  Result<uint32_t> matched_readers() const {
    dds_publication_matched_status_t st;
    if (auto ok = check(dds_get_publication_matched_status(writer_.get(), &st),
                        "dds_get_publication_matched_status");
        !ok)
      return std::unexpected(ok.error());
    return st.current_count;
  }

  /// Waits until at least `n` readers match; false on timeout.
  bool wait_for_readers(uint32_t n, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      auto m = matched_readers();
      if (m && *m >= n) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  dds_entity_t handle() const { return writer_.get(); }

 private:
  Writer() = default;

  template <class F>
  Result<void> with_c(const M& sample, F&& f, const char* what) {
    C c;
    std::memset(&c, 0, sizeof c);
    msg::to_c(sample, c);
    const dds_return_t ret = f(c);
    dds_sample_free(&c, &msg::Topic<M>::descriptor(), DDS_FREE_CONTENTS);
    return check(ret, what);
  }

  Entity topic_;
  Entity writer_;
};

template <class M>
class Reader {
 public:
  using C = typename msg::Topic<M>::C;

  static Result<Reader> create(const Participant& participant,
                               const QosProfile& profile = msg::Topic<M>::qos()) {
    Reader r;
    Qos qos = make_qos(profile);
    auto topic = create_topic<M>(participant);
    if (!topic) return std::unexpected(topic.error());
    r.topic_ = std::move(*topic);
    auto reader =
        check_entity(dds_create_reader(participant.handle(), r.topic_.get(), qos.get(), nullptr),
                     std::string("dds_create_reader ") + msg::Topic<M>::kName);
    if (!reader) return std::unexpected(reader.error());
    r.reader_ = Entity(*reader);
    r.rejected_ = std::make_unique<std::atomic<uint64_t>>(0);
    return r;
  }

  /// Takes up to `max` samples. Invalid samples are dropped and logged; instance-state changes
  /// (valid_data false) are returned so callers see disposals and lost writers.
  Result<std::vector<Sample<M>>> take(uint32_t max = 64) {
    return take(max, [](const M&, const std::string&) {});
  }

  /// As take(), and calls `on_reject(sample, reason)` for each invalid sample, so that a
  /// receiver can answer a bad request (its key fields may still identify it).
  template <class OnReject>
  Result<std::vector<Sample<M>>> take(uint32_t max, OnReject&& on_reject) {
    std::vector<void*> ptrs(max, nullptr);
    std::vector<dds_sample_info_t> infos(max);
    const dds_return_t n = dds_take(reader_.get(), ptrs.data(), infos.data(), max, max);
    if (n < 0) return std::unexpected(make_error(n, "dds_take"));
    std::vector<Sample<M>> out;
    out.reserve(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      Sample<M> s{msg::from_c(*static_cast<const C*>(ptrs[i])),
                  {infos[i].valid_data, infos[i].instance_state, infos[i].source_timestamp,
                   infos[i].publication_handle}};
      if (s.info.valid_data) {
        if (auto ok = msg::validate(s.data); !ok) {
          rejected_->fetch_add(1);
          spdlog::warn("{}: rejected a sample: {}", msg::Topic<M>::kName, ok.error());
          on_reject(s.data, ok.error());
          continue;
        }
      }
      out.push_back(std::move(s));
    }
    if (n > 0) (void)dds_return_loan(reader_.get(), ptrs.data(), n);
    return out;
  }

  /// Liveliness of the matched writers (counts of alive and not-alive writers).
  Result<dds_liveliness_changed_status_t> liveliness() const {
    dds_liveliness_changed_status_t st;
    if (auto ok = check(dds_get_liveliness_changed_status(reader_.get(), &st),
                        "dds_get_liveliness_changed_status");
        !ok)
      return std::unexpected(ok.error());
    return st;
  }

  /// Number of matched writers now.
  Result<uint32_t> matched_writers() const {
    dds_subscription_matched_status_t st;
    if (auto ok = check(dds_get_subscription_matched_status(reader_.get(), &st),
                        "dds_get_subscription_matched_status");
        !ok)
      return std::unexpected(ok.error());
    return st.current_count;
  }

  /// Samples dropped by validation since creation.
  uint64_t rejected() const { return rejected_->load(); }

  dds_entity_t handle() const { return reader_.get(); }

 private:
  Reader() = default;
  Entity topic_;
  Entity reader_;
  std::unique_ptr<std::atomic<uint64_t>> rejected_;
};

}  // namespace kvp::dds
