scenario: calib-walk-4cam
description: the office's 4 Kinect v2 (depth only, 15 Hz, no furniture) and one person walking a loop through the room for 40 s, for calibration refinement from people
seed: 23
duration_s: 40
truth_rate_hz: 15
room: {size: [8, 6], height: 3.0}
cameras:
  - {id: cam0, sensor: kinect2, position: [0.15, 0.15, 2.6], look_at: [4.0, 3.0, 0.9], rate_hz: 15, clock_offset_ms: 2.0, streams: [depth]}
  - {id: cam1, sensor: kinect2, position: [7.85, 0.15, 2.6], look_at: [4.0, 3.0, 0.9], rate_hz: 15, clock_offset_ms: -3.5, streams: [depth]}
  - {id: cam2, sensor: kinect2, position: [7.85, 5.85, 2.6], look_at: [4.0, 3.0, 0.9], rate_hz: 15, clock_offset_ms: 1.0, streams: [depth]}
  - {id: cam3, sensor: kinect2, position: [0.15, 5.85, 2.6], look_at: [4.0, 3.0, 0.9], rate_hz: 15, clock_offset_ms: -0.5, streams: [depth]}
people:
  - id: 1
    name: walker
    height_m: 1.75
    shirt: [200, 40, 40]
    trousers: [40, 40, 90]
    start: [1.5, 1.5]
    heading_deg: 0
    script:
      - {walk: [[6.5, 1.5], [6.5, 4.5], [1.5, 4.5], [1.5, 1.5], [4.0, 3.0], [6.0, 2.0], [3.0, 4.0]], speed_mps: 1.0}
