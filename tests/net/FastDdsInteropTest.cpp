// The other DDS vendor: eProsima Fast DDS (Debian's libfastrtps-dev, ROS 2's default
// middleware) subscribes to percept's /percept/tracks as a ROS 2 node would: topic
// "rt/percept/tracks", type "percept_msgs::msg::dds_::Tracks_", best effort, no partition. Its
// reader decodes the CDR here field by field, so the wire layout, the names and the QoS are
// checked against another implementation of the standard.
#include "percept/net/Bus.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <thread>

namespace percept::net {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

struct JointData {
    std::array<double, 3> p{};
    std::array<double, 6> cov{};
    float confidence = 0;
    bool valid = false;
};
struct TrackData {
    std::int64_t id = 0, stable_id = 0;
    std::string name;
    std::array<double, 3> position{}, velocity{};
    bool has_skeleton = false;
    std::vector<JointData> joints;
    float score = 0;
    std::int64_t skeleton_id = 0;
    double height_m = 0;
    bool fallen = false;
    std::int64_t first_seen_ns = 0, last_seen_ns = 0;
    float confidence = 0;
};
struct TracksData {
    std::int64_t stamp_ns = 0;
    std::vector<TrackData> items;
};

// percept_msgs/msg/Tracks as ROS 2's rosidl would lay it out in CDR (XCDR1, final).
class TracksType : public dds::TopicDataType {
public:
    TracksType() {
        setName("percept_msgs::msg::dds_::Tracks_");
        m_typeSize = 4 + (1u << 20);
        m_isGetKeyDefined = false;
    }
    bool serialize(void*, SerializedPayload_t*) override { return false; }  // this side only reads
    bool deserialize(SerializedPayload_t* payload, void* data) override {
        auto& out = *static_cast<TracksData*>(data);
        eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->length);
        eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
        try {
            cdr.read_encapsulation();
            cdr >> out.stamp_ns;
            std::uint32_t n = 0;
            cdr >> n;
            out.items.resize(n);
            for (TrackData& t : out.items) {
                cdr >> t.id >> t.stable_id >> t.name;
                cdr.deserializeArray(t.position.data(), 3);
                cdr.deserializeArray(t.velocity.data(), 3);
                cdr >> t.has_skeleton;
                std::uint32_t joints = 0;
                cdr >> joints;
                t.joints.resize(joints);
                for (JointData& j : t.joints) {
                    cdr.deserializeArray(j.p.data(), 3);
                    cdr.deserializeArray(j.cov.data(), 6);
                    cdr >> j.confidence >> j.valid;
                }
                cdr >> t.score >> t.skeleton_id >> t.height_m >> t.fallen >> t.first_seen_ns >> t.last_seen_ns >> t.confidence;
            }
        } catch (const std::exception&) {
            return false;
        }
        return true;
    }
    std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
        return [] { return 0u; };
    }
    void* createData() override { return new TracksData(); }
    void deleteData(void* data) override { delete static_cast<TracksData*>(data); }
    bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

TEST(FastDdsInterop, AFastDdsReaderGetsPerceptsTracksAsRos2Would) {
    constexpr int kDomain = 41;
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipant* participant = factory->create_participant(kDomain, dds::PARTICIPANT_QOS_DEFAULT);
    ASSERT_NE(participant, nullptr);
    dds::TypeSupport type(new TracksType());
    ASSERT_EQ(type.register_type(participant), ReturnCode_t::RETCODE_OK);
    dds::Topic* topic = participant->create_topic("rt/percept/tracks", type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    ASSERT_NE(topic, nullptr);
    dds::Subscriber* subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;  // rclcpp::SensorDataQoS()
    dds::DataReader* reader = subscriber->create_datareader(topic, rq);
    ASSERT_NE(reader, nullptr);

    Bus bus({kDomain, "percept", true});
    Publisher<TracksMessage> pub(bus);
    TracksMessage m;
    m.stamp_ns = 1'700'000'000'123'456'789;
    Track a;
    a.id = 7;
    a.stable_id = 2;
    a.name = "ada";
    a.position = Eigen::Vector3d(1.5, -2.25, 0);
    a.velocity = Eigen::Vector3d(0.5, 0, 0);
    a.height_m = 1.71;
    a.fallen = true;
    a.first_seen_ns = 10;
    a.last_seen_ns = 20;
    a.confidence = 0.75f;
    Skeleton3D s;
    s.id = 99;
    s.score = 0.5f;
    s.joints[3].valid = true;
    s.joints[3].position = Eigen::Vector3d(1, 2, 3);
    s.joints[3].covariance = Eigen::Matrix3d::Identity() * 0.04;
    s.joints[3].confidence = 0.25f;
    a.skeleton = s;
    Track b;
    b.id = 8;
    m.tracks = {a, b};

    TracksData got;
    dds::SampleInfo info;
    bool received = false;
    // Discovery between two vendors takes a moment: publish until the reader has one.
    for (int i = 0; i < 100 && !received; ++i) {
        pub.Publish(m);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        received = reader->take_next_sample(&got, &info) == ReturnCode_t::RETCODE_OK && info.valid_data;
    }
    subscriber->delete_datareader(reader);
    participant->delete_subscriber(subscriber);
    participant->delete_topic(topic);
    factory->delete_participant(participant);
    ASSERT_TRUE(received) << "Fast DDS saw nothing on rt/percept/tracks in 10 s";
    EXPECT_EQ(got.stamp_ns, m.stamp_ns);
    ASSERT_EQ(got.items.size(), 2u);
    const TrackData& t = got.items[0];
    EXPECT_EQ(t.id, 7);
    EXPECT_EQ(t.stable_id, 2);
    EXPECT_EQ(t.name, "ada");
    EXPECT_DOUBLE_EQ(t.position[1], -2.25);
    EXPECT_DOUBLE_EQ(t.velocity[0], 0.5);
    EXPECT_TRUE(t.has_skeleton);
    ASSERT_EQ(t.joints.size(), static_cast<std::size_t>(kNumJoints));
    EXPECT_TRUE(t.joints[3].valid);
    EXPECT_FALSE(t.joints[2].valid);
    EXPECT_DOUBLE_EQ(t.joints[3].p[2], 3.0);
    EXPECT_DOUBLE_EQ(t.joints[3].cov[0], 0.04);
    EXPECT_DOUBLE_EQ(t.joints[3].cov[3], 0.04);
    EXPECT_FLOAT_EQ(t.joints[3].confidence, 0.25f);
    EXPECT_FLOAT_EQ(t.score, 0.5f);
    EXPECT_EQ(t.skeleton_id, 99);
    EXPECT_DOUBLE_EQ(t.height_m, 1.71);
    EXPECT_TRUE(t.fallen);
    EXPECT_EQ(t.first_seen_ns, 10);
    EXPECT_EQ(t.last_seen_ns, 20);
    EXPECT_FLOAT_EQ(t.confidence, 0.75f);
    EXPECT_FALSE(got.items[1].has_skeleton);
    EXPECT_EQ(got.items[1].id, 8);
}

}  // namespace
}  // namespace percept::net
