/// @file
/// ROS 2 topics on Eclipse Cyclone DDS, without ROS 2 (docs/ros2.md): a `Participant` in the
/// domain of `ROS_DOMAIN_ID`, and a typed `Writer` / `Reader` per topic with ROS 2's names
/// (`rt/<name>`, `pkg::msg::dds_::Type_`), ROS 2's QoS profiles and XCDR1 on the wire, so that
/// a ROS 2 node on `rmw_cyclonedds_cpp` (or any DDS-based rmw) exchanges samples with it.
///
/// Setup (constructors) throws `ros2::Error`, naming the topic, its type and what DDS refused.
/// The cyclic calls (`write`, `take_latest`, the status queries) are `noexcept` and allocate
/// nothing on Parallax's side; what Cyclone allocates inside `dds_write` (the serialised
/// sample) and `dds_take` (string and sequence buffers that grow) is Cyclone's, and after the
/// first sample of a given size a take reuses the buffers.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "parallax/ros2/messages.hpp"
#include "parallax/ros2/names.hpp"

namespace parallax::ros2 {

/// DDS refused to set something up: the message names the entity (topic and type) and DDS's
/// reason.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The QoS a topic is published and subscribed with: rclcpp's profiles, of which DDS sees
/// reliability, history depth and durability (deadline, lifespan and liveliness stay at
/// their DDS defaults, as ROS 2's "system default" leaves them).
struct Qos {
  enum class Reliability : std::uint8_t { best_effort, reliable };
  enum class Durability : std::uint8_t { volatile_, transient_local };
  Reliability reliability = Reliability::reliable;
  Durability durability = Durability::volatile_;
  int depth = 10;  ///< keep last `depth` samples, ≥ 1

  /// rclcpp's `SensorDataQoS`: best effort, keep last 5, volatile (images, camera info).
  static constexpr Qos sensor_data() noexcept {
    return {Reliability::best_effort, Durability::volatile_, 5};
  }
  /// rclcpp's default (`QoS(10)`): reliable, keep last 10, volatile (twist, status, joints).
  static constexpr Qos default_profile() noexcept {
    return {Reliability::reliable, Durability::volatile_, 10};
  }
};

/// The DDS name of a QoS policy id (as `last_policy_id` of an incompatible-QoS status gives
/// it), e.g. "reliability"; "policy <id>" for one not listed.
inline std::string qos_policy_name(std::uint32_t id) {
  switch (id) {
    case DDS_USERDATA_QOS_POLICY_ID:
      return "user_data";
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "durability";
    case DDS_PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID:
      return "latency_budget";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case DDS_PARTITION_QOS_POLICY_ID:
      return "partition";
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return "destination_order";
    case DDS_HISTORY_QOS_POLICY_ID:
      return "history";
    case DDS_RESOURCELIMITS_QOS_POLICY_ID:
      return "resource_limits";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID:
      // Cyclone's count for endpoints whose types (both with type information) differ
      return "type_consistency (the types differ)";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "data_representation";
    default:
      return "policy " + std::to_string(id);
  }
}

namespace detail {

/// Owns one DDS entity handle (deleting it deletes its children).
class Entity {
 public:
  Entity() noexcept = default;
  explicit Entity(dds_entity_t h) noexcept : h_(h) {}
  Entity(Entity&& o) noexcept : h_(std::exchange(o.h_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { reset(); }
  dds_entity_t get() const noexcept { return h_; }

 private:
  void reset() noexcept {
    if (h_ > 0) (void)dds_delete(h_);
    h_ = 0;
  }
  dds_entity_t h_ = 0;
};

inline dds_entity_t checked(dds_entity_t h, const std::string& what) {
  if (h < 0) throw Error(what + ": " + dds_strretcode(h));
  return h;
}

/// A DDS QoS object with the profile's policies and XCDR1, freed at scope exit.
class QosObject {
 public:
  explicit QosObject(const Qos& q) : q_(dds_create_qos()) {
    if (q_ == nullptr) throw Error("cannot allocate a DDS QoS");
    dds_qset_reliability(q_,
                         q.reliability == Qos::Reliability::reliable ? DDS_RELIABILITY_RELIABLE
                                                                     : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_durability(q_, q.durability == Qos::Durability::transient_local
                                ? DDS_DURABILITY_TRANSIENT_LOCAL
                                : DDS_DURABILITY_VOLATILE);
    dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, q.depth);
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(q_, 1, &xcdr1);
  }
  QosObject(const QosObject&) = delete;
  QosObject& operator=(const QosObject&) = delete;
  ~QosObject() { dds_delete_qos(q_); }
  const dds_qos_t* get() const noexcept { return q_; }

 private:
  dds_qos_t* q_;
};

}  // namespace detail

/// One DDS domain participant: what a ROS 2 context is on DDS. Deleting it deletes every
/// topic, writer and reader made from it, so it must outlive them.
class Participant {
 public:
  /// Joins `domain` (default: `ROS_DOMAIN_ID`, see names.hpp). Cyclone's own configuration
  /// (network interface, peers) comes from `CYCLONEDDS_URI` as for every Cyclone process.
  explicit Participant(int domain = domain_id_from_environment()) : domain_(domain) {
    if (domain < 0 || domain > kMaxDomainId)
      throw NameError("DDS domain " + std::to_string(domain) + " is not in [0, " +
                      std::to_string(kMaxDomainId) + "]");
    // rmw's participant user data: the security enclave, "/" when security is off
    dds_qos_t* q = dds_create_qos();
    if (q == nullptr) throw Error("cannot allocate a DDS QoS");
    static constexpr char kEnclave[] = "enclave=/;";
    dds_qset_userdata(q, kEnclave, sizeof kEnclave - 1);
    const dds_entity_t h = dds_create_participant(static_cast<dds_domainid_t>(domain), q, nullptr);
    dds_delete_qos(q);
    pp_ = detail::Entity(detail::checked(h, "cannot join DDS domain " + std::to_string(domain)));
  }
  dds_entity_t handle() const noexcept { return pp_.get(); }
  int domain() const noexcept { return domain_; }

 private:
  int domain_;
  detail::Entity pp_;
};

/// Matching with the other side of a topic, for health checks and fault reports.
struct MatchStatus {
  std::uint32_t matched = 0;           ///< endpoints matched now
  std::uint32_t incompatible_qos = 0;  ///< endpoints refused for QoS, in total
  std::uint32_t last_policy_id = 0;    ///< the policy of the last refusal (`qos_policy_name`)
};

namespace detail {

/// The endpoints DDS has discovered on `dds_topic` (its builtin DCPSPublication or
/// DCPSSubscription reader `builtin`) whose type name is not `type_name`, in words: "a writer
/// of <type> (participant <first 4 bytes of its GUID>…)", separated by "; ".
inline std::string type_conflicts(dds_entity_t builtin, const std::string& dds_topic,
                                  const char* type_name, const char* kind) {
  std::string out;
  void* samples[64] = {};
  dds_sample_info_t infos[64];
  const dds_return_t n = dds_read(builtin, samples, infos, 64, 64);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
    if (e->topic_name == nullptr || e->type_name == nullptr || dds_topic != e->topic_name ||
        std::string_view(type_name) == e->type_name)
      continue;
    char prefix[9];
    std::snprintf(prefix, sizeof prefix, "%02x%02x%02x%02x", e->participant_key.v[0],
                  e->participant_key.v[1], e->participant_key.v[2], e->participant_key.v[3]);
    out += std::string(out.empty() ? "" : "; ") + "a " + kind + " of " + e->type_name +
           " (participant " + prefix + "…)";
  }
  if (n > 0) (void)dds_return_loan(builtin, samples, n);
  return out;
}

template <class M>
class Endpoint {
 public:
  const std::string& topic() const noexcept { return dds_topic_; }
  /// "rt/name (pkg/msg/Type)", as errors name it.
  std::string describe() const { return dds_topic_ + " (" + MessageType<M>::ros_name + ")"; }

 protected:
  Endpoint(Participant& p, std::string_view ros_topic, const Qos& qos, bool raw_topic)
      : participant_(p.handle()),
        dds_topic_(raw_topic ? std::string(ros_topic) : dds_topic_name(ros_topic)) {
    if (qos.depth < 1)
      throw NameError(describe() + ": history depth must be >= 1, got " +
                      std::to_string(qos.depth));
    topic_ = Entity(checked(dds_create_topic(p.handle(), MessageType<M>::descriptor(),
                                             dds_topic_.c_str(), nullptr, nullptr),
                            describe() + ": cannot create the topic"));
  }

  /// What keeps this endpoint from matching others on its topic, in words ("" if nothing):
  /// endpoints of the other side (`other`: DDS_BUILTIN_TOPIC_DCPSPUBLICATION for a reader,
  /// DCPSSUBSCRIPTION for a writer) with another type name, and refusals for QoS.
  std::string problems(dds_entity_t other, const char* kind, const MatchStatus& m) const {
    if (builtin_.get() <= 0)
      builtin_ = Entity(dds_create_reader(participant_, other, nullptr, nullptr));
    std::string out;
    if (builtin_.get() > 0) {
      const std::string c = type_conflicts(builtin_.get(), dds_topic_,
                                           MessageType<M>::descriptor()->m_typename, kind);
      if (!c.empty())
        out = describe() + ": not matched, another type: " + c + "; this side is " +
              MessageType<M>::descriptor()->m_typename;
    }
    if (m.incompatible_qos > 0)
      out += std::string(out.empty() ? "" : "; ") + describe() + ": " +
             std::to_string(m.incompatible_qos) + " " + kind +
             (m.incompatible_qos == 1 ? "" : "s") + " refused for QoS policy '" +
             qos_policy_name(m.last_policy_id) + "'";
    return out;
  }

  dds_entity_t participant_;
  std::string dds_topic_;
  Entity topic_;
  mutable Entity builtin_;
};

}  // namespace detail

/// Publishes `M` on one ROS 2 topic.
template <class M>
class Writer : public detail::Endpoint<M> {
 public:
  /// `raw_topic`: `ros_topic` is the DDS topic itself, without ROS 2's `rt` prefix (rmw's own
  /// topics, such as ros_discovery_info).
  Writer(Participant& p, std::string_view ros_topic, const Qos& qos = Qos::default_profile(),
         bool raw_topic = false)
      : detail::Endpoint<M>(p, ros_topic, qos, raw_topic) {
    const detail::QosObject q(qos);
    writer_ = detail::Entity(
        detail::checked(dds_create_writer(p.handle(), this->topic_.get(), q.get(), nullptr),
                        this->describe() + ": cannot create a writer"));
  }

  /// Writes one sample; false if DDS refused it (counted in `failed()`).
  bool write(const M& sample) noexcept {
    if (dds_write(writer_.get(), &sample) == DDS_RETCODE_OK) return true;
    ++failed_;
    return false;
  }
  std::uint64_t failed() const noexcept { return failed_; }

  /// Readers matched now, and those refused for QoS.
  MatchStatus status() const noexcept {
    MatchStatus s;
    dds_publication_matched_status_t m{};
    if (dds_get_publication_matched_status(writer_.get(), &m) == DDS_RETCODE_OK)
      s.matched = m.current_count;
    dds_offered_incompatible_qos_status_t q{};
    if (dds_get_offered_incompatible_qos_status(writer_.get(), &q) == DDS_RETCODE_OK) {
      s.incompatible_qos = q.total_count;
      s.last_policy_id = q.last_policy_id;
    }
    return s;
  }
  /// Why readers on this topic do not match, in words ("" if nothing): readers of another
  /// type, readers refused for QoS. For health checks (allocates), not the cyclic path.
  std::string mismatch() const {
    return this->problems(DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, "reader", status());
  }
  dds_entity_t handle() const noexcept { return writer_.get(); }

 private:
  detail::Entity writer_;
  std::uint64_t failed_ = 0;
};

/// Subscribes `M` on one ROS 2 topic and keeps the newest sample.
template <class M>
class Reader : public detail::Endpoint<M> {
 public:
  /// `raw_topic` as for `Writer`.
  Reader(Participant& p, std::string_view ros_topic, const Qos& qos = Qos::default_profile(),
         bool raw_topic = false)
      : detail::Endpoint<M>(p, ros_topic, qos, raw_topic) {
    const detail::QosObject q(qos);
    reader_ = detail::Entity(
        detail::checked(dds_create_reader(p.handle(), this->topic_.get(), q.get(), nullptr),
                        this->describe() + ": cannot create a reader"));
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader() { dds_sample_free(&sample_, MessageType<M>::descriptor(), DDS_FREE_CONTENTS); }

  /// Takes every sample waiting and keeps the newest valid one in `latest()`; returns how many
  /// valid samples were taken (0: nothing new, `latest()` unchanged).
  int take_latest() noexcept {
    int n = 0;
    while (take_next()) ++n;
    return n;
  }
  /// Takes the oldest sample waiting into `latest()`, for a caller that acts on every sample;
  /// false when none is waiting (`latest()` unchanged).
  bool take_next() noexcept {
    for (;;) {
      void* buf = &sample_;
      dds_sample_info_t info;
      if (dds_take(reader_.get(), &buf, &info, 1, 1) <= 0) return false;
      if (info.valid_data) {  // else a dispose or unregister notice: skipped
        source_ns_ = info.source_timestamp;
        has_sample_ = true;
        ++taken_;
        return true;
      }
    }
  }
  /// The newest sample taken (zero-initialised before the first).
  const M& latest() const noexcept { return sample_; }
  bool has_sample() const noexcept { return has_sample_; }
  /// The writer's source timestamp of `latest()` [ns since the Unix epoch].
  std::int64_t source_ns() const noexcept { return source_ns_; }
  std::uint64_t taken() const noexcept { return taken_; }

  /// Writers matched now, and those refused for QoS.
  MatchStatus status() const noexcept {
    MatchStatus s;
    dds_subscription_matched_status_t m{};
    if (dds_get_subscription_matched_status(reader_.get(), &m) == DDS_RETCODE_OK)
      s.matched = m.current_count;
    dds_requested_incompatible_qos_status_t q{};
    if (dds_get_requested_incompatible_qos_status(reader_.get(), &q) == DDS_RETCODE_OK) {
      s.incompatible_qos = q.total_count;
      s.last_policy_id = q.last_policy_id;
    }
    return s;
  }
  /// Why writers on this topic do not match, in words ("" if nothing): writers of another
  /// type, writers refused for QoS. For health checks (allocates), not the cyclic path.
  std::string mismatch() const {
    return this->problems(DDS_BUILTIN_TOPIC_DCPSPUBLICATION, "writer", status());
  }
  dds_entity_t handle() const noexcept { return reader_.get(); }

 private:
  detail::Entity reader_;
  M sample_{};
  bool has_sample_ = false;
  std::int64_t source_ns_ = 0;
  std::uint64_t taken_ = 0;
};

}  // namespace parallax::ros2
