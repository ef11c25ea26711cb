#include "percept/net/Bus.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"
#include "percept/net/internal/Codec.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <type_traits>

namespace percept::net {
namespace {

// Each message type: its topic, QoS, generated descriptor and codec.
template <typename T>
struct Traits;

template <>
struct Traits<NodeOutput> {
    using Msg = percept_msg_NodeOutput;
    using Encoder = internal::NodeOutputEncoder;
    static constexpr const char* kTopic = "percept_node_output";
    static const dds_topic_descriptor_t* Descriptor() { return &percept_msg_NodeOutput_desc; }
    // Per-frame outputs: a late frame is worth less than the next one.
    static void Qos(dds_qos_t* q) {
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 32);  // per camera (the key)
        dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    }
};

template <>
struct Traits<TracksMessage> {
    using Msg = percept_msgs_msg_dds__Tracks_;
    using Encoder = internal::TracksEncoder;
    // ROS 2's name for the topic /percept/tracks (docs/network.md).
    static constexpr const char* kTopic = "rt/percept/tracks";
    static constexpr bool kOpenToRos2 = true;
    static const dds_topic_descriptor_t* Descriptor() { return &percept_msgs_msg_dds__Tracks__desc; }
    // Clients want the newest state.
    static void Qos(dds_qos_t* q) {
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 4);
        dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    }
};

template <>
struct Traits<NodeStatus> {
    using Msg = percept_msg_NodeStatus;
    using Encoder = internal::NodeStatusEncoder;
    static constexpr const char* kTopic = "percept_node_status";
    static const dds_topic_descriptor_t* Descriptor() { return &percept_msg_NodeStatus_desc; }
    // Every node's latest heartbeat, also for a master that starts later (keyed by node).
    static void Qos(dds_qos_t* q) {
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
        dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    }
};

template <>
struct Traits<NetworkCalibrationMessage> {
    using Msg = percept_msg_NetworkCalibration;
    using Encoder = internal::NetworkCalibrationEncoder;
    static constexpr const char* kTopic = "percept_network_calibration";
    static const dds_topic_descriptor_t* Descriptor() { return &percept_msg_NetworkCalibration_desc; }
    // The master's one current calibration, also for nodes and clients that join later.
    static void Qos(dds_qos_t* q) {
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(500));
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
        dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    }
};

template <>
struct Traits<ClockRequest> {
    using Msg = percept_msg_ClockRequest;
    using Encoder = internal::ClockRequestEncoder;
    static constexpr const char* kTopic = "percept_clock_request";
    static const dds_topic_descriptor_t* Descriptor() { return &percept_msg_ClockRequest_desc; }
    // An exchange that is lost or slow is worth nothing: the next one replaces it.
    static void Qos(dds_qos_t* q) {
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
        dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    }
};

template <>
struct Traits<ClockReply> {
    using Msg = percept_msg_ClockReply;
    using Encoder = internal::ClockReplyEncoder;
    static constexpr const char* kTopic = "percept_clock_reply";
    static const dds_topic_descriptor_t* Descriptor() { return &percept_msg_ClockReply_desc; }
    static void Qos(dds_qos_t* q) {
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 4);  // per node (the key)
        dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    }
};

template <typename T, typename = void>
struct OpenToRos2 : std::false_type {};
template <typename T>
struct OpenToRos2<T, std::void_t<decltype(Traits<T>::kOpenToRos2)>> : std::bool_constant<Traits<T>::kOpenToRos2> {};

void Check(dds_return_t rc, const char* what) {
    if (rc < 0) PERCEPT_THROW("DDS: {} failed: {}", what, dds_strretcode(rc));
}

struct QosPtr {
    dds_qos_t* q = dds_create_qos();
    ~QosPtr() { dds_delete_qos(q); }
};

}  // namespace

struct Bus::Impl {
    dds_entity_t participant = 0;
    dds_entity_t publisher = 0, subscriber = 0;
    // Without a partition, for the topics ROS 2 reads (BusConfig::ros2): made when first used.
    dds_entity_t open_publisher = 0, open_subscriber = 0;
    dds_entity_t OpenPublisher() {
        if (open_publisher <= 0) Check(open_publisher = dds_create_publisher(participant, nullptr, nullptr), "creating a publisher");
        return open_publisher;
    }
    dds_entity_t OpenSubscriber() {
        if (open_subscriber <= 0) Check(open_subscriber = dds_create_subscriber(participant, nullptr, nullptr), "creating a subscriber");
        return open_subscriber;
    }
    std::map<std::string, dds_entity_t> topics;

    dds_entity_t Topic(const char* name, const dds_topic_descriptor_t* desc) {
        const auto it = topics.find(name);
        if (it != topics.end()) return it->second;
        const dds_entity_t t = dds_create_topic(participant, desc, name, nullptr, nullptr);
        Check(t, "creating a topic");
        topics[name] = t;
        return t;
    }
    ~Impl() {
        if (participant > 0) dds_delete(participant);
    }
};

Bus::Bus(BusConfig config) : config_(std::move(config)), impl_(std::make_unique<Impl>()) {
    if (config_.domain < 0 || config_.domain > 230) PERCEPT_THROW("network: a DDS domain id is 0..230, not {}", config_.domain);
    if (config_.partition.empty() || config_.partition.size() > 64 ||
        !std::all_of(config_.partition.begin(), config_.partition.end(), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
        })) {
        PERCEPT_THROW("network: partition '{}' must be 1..64 of [A-Za-z0-9_.-]", config_.partition);
    }
    impl_->participant = dds_create_participant(static_cast<dds_domainid_t>(config_.domain), nullptr, nullptr);
    Check(impl_->participant, "creating the DDS participant");
    QosPtr qos;
    dds_qset_partition1(qos.q, config_.partition.c_str());
    impl_->publisher = dds_create_publisher(impl_->participant, qos.q, nullptr);
    Check(impl_->publisher, "creating the publisher");
    impl_->subscriber = dds_create_subscriber(impl_->participant, qos.q, nullptr);
    Check(impl_->subscriber, "creating the subscriber");
}

Bus::~Bus() = default;

template <typename T>
struct Publisher<T>::Impl {
    dds_entity_t writer = 0;
    typename Traits<T>::Encoder encoder;
};

template <typename T>
Publisher<T>::Publisher(Bus& bus) : impl_(std::make_unique<Impl>()) {
    QosPtr qos;
    Traits<T>::Qos(qos.q);
    const dds_entity_t topic = bus.impl().Topic(Traits<T>::kTopic, Traits<T>::Descriptor());
    const bool open = OpenToRos2<T>::value && bus.config().ros2;
    impl_->writer = dds_create_writer(open ? bus.impl().OpenPublisher() : bus.impl().publisher, topic, qos.q, nullptr);
    Check(impl_->writer, "creating a writer");
}

template <typename T>
Publisher<T>::~Publisher() {
    if (impl_ && impl_->writer > 0) dds_delete(impl_->writer);
}

template <typename T>
void Publisher<T>::Publish(const T& message) {
    const auto& msg = impl_->encoder.Encode(message);
    Check(dds_write(impl_->writer, &msg), "writing a sample");
}

template <typename T>
int Publisher<T>::Matched() const {
    dds_publication_matched_status_t status{};
    Check(dds_get_publication_matched_status(impl_->writer, &status), "reading the matched status");
    return static_cast<int>(status.current_count);
}

template <typename T>
struct Subscriber<T>::Impl {
    dds_entity_t reader = 0;
    dds_entity_t waitset = 0;
};

template <typename T>
Subscriber<T>::Subscriber(Bus& bus) : impl_(std::make_unique<Impl>()) {
    QosPtr qos;
    Traits<T>::Qos(qos.q);
    const dds_entity_t topic = bus.impl().Topic(Traits<T>::kTopic, Traits<T>::Descriptor());
    const bool open = OpenToRos2<T>::value && bus.config().ros2;
    impl_->reader = dds_create_reader(open ? bus.impl().OpenSubscriber() : bus.impl().subscriber, topic, qos.q, nullptr);
    Check(impl_->reader, "creating a reader");
    Check(dds_set_status_mask(impl_->reader, DDS_DATA_AVAILABLE_STATUS), "setting the reader's status mask");
    impl_->waitset = dds_create_waitset(bus.impl().participant);
    Check(impl_->waitset, "creating a waitset");
    Check(dds_waitset_attach(impl_->waitset, impl_->reader, impl_->reader), "attaching the reader");
}

template <typename T>
Subscriber<T>::~Subscriber() {
    if (!impl_) return;
    if (impl_->waitset > 0) dds_delete(impl_->waitset);
    if (impl_->reader > 0) dds_delete(impl_->reader);
}

template <typename T>
bool Subscriber<T>::Wait(std::chrono::milliseconds timeout) {
    dds_attach_t triggered = 0;
    const dds_return_t n = dds_waitset_wait(impl_->waitset, &triggered, 1, DDS_MSECS(timeout.count()));
    Check(n, "waiting for data");
    return n > 0;
}

template <typename T>
std::vector<T> Subscriber<T>::Take(std::size_t max) {
    std::vector<T> out;
    constexpr std::size_t kBatch = 16;
    void* samples[kBatch] = {};
    dds_sample_info_t info[kBatch];
    while (out.size() < max) {
        const std::size_t want = std::min(kBatch, max - out.size());
        const dds_return_t n = dds_take(impl_->reader, samples, info, want, static_cast<std::uint32_t>(want));
        Check(n, "taking samples");
        if (n == 0) break;
        for (dds_return_t i = 0; i < n; ++i) {
            if (!info[i].valid_data) continue;
            try {
                out.push_back(internal::Decode(*static_cast<const typename Traits<T>::Msg*>(samples[i])));
            } catch (const Error& e) {
                ++rejected_;
                last_rejection_ = e.what();
                log::WarnLimited("net-rejected", 5.0, "network: a {} sample was dropped: {}", Traits<T>::kTopic, e.what());
            }
        }
        dds_return_loan(impl_->reader, samples, n);
        if (n < static_cast<dds_return_t>(want)) break;
    }
    return out;
}

template class Publisher<NodeOutput>;
template class Publisher<TracksMessage>;
template class Publisher<NodeStatus>;
template class Publisher<NetworkCalibrationMessage>;
template class Subscriber<NodeOutput>;
template class Subscriber<TracksMessage>;
template class Subscriber<NodeStatus>;
template class Subscriber<NetworkCalibrationMessage>;
template class Publisher<ClockRequest>;
template class Publisher<ClockReply>;
template class Subscriber<ClockRequest>;
template class Subscriber<ClockReply>;

}  // namespace percept::net
