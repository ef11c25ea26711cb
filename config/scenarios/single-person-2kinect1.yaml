scenario: single-person-2kinect1
description: two Kinect v1 (640x480 structured light) watch one person moving freely in a 5x4 m room, 30 s
seed: 53
duration_s: 30
room: {size: [5, 4], height: 2.7}
cameras:
  - {id: k0, sensor: kinect1, position: [0.15, 0.15, 2.2], look_at: [2.5, 2.0, 0.9], clock_offset_ms: 4.0}
  - {id: k1, sensor: kinect1, position: [4.85, 0.15, 2.2], look_at: [2.5, 2.0, 0.9], clock_offset_ms: -4.0}
people:
  - id: 1
    name: eve
    height_m: 1.72
    start: [1.5, 2.5]
    heading_deg: 0
    script:
      - {walk: [[3.5, 2.5], [3.5, 1.5]], speed_mps: 0.9}
      - {gesture: 4}
      - {walk: [[1.5, 1.5], [2.5, 3.0]], speed_mps: 1.1}
      - {bend: 3}
      - {stand: 2}
      - {walk: [[3.8, 2.8], [1.2, 2.2]], speed_mps: 0.7}
      - {gesture: 3}
      - {walk: [[2.5, 1.2]], speed_mps: 1.0}
