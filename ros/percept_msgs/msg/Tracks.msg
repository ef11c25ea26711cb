# The percept master's tracks at one stamp (nanoseconds on the master's clock), on the topic
# /percept/tracks (percept master --ros2; subscribe best effort, e.g. rclcpp::SensorDataQoS()).
int64 stamp_ns
Track[<=512] items
