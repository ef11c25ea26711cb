# A ROS 2 message package (build it in a colcon workspace; percept's own build ignores it).
cmake_minimum_required(VERSION 3.8)
project(percept_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME} "msg/Joint3.msg" "msg/Skeleton3.msg" "msg/Track.msg" "msg/Tracks.msg")
ament_package()
