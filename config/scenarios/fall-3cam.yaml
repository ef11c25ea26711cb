scenario: fall-3cam
description: 3 Kinect v2 in a 6x5 m room, one person walks and falls, another walks on, 14 s (the viewer's test)
seed: 23
duration_s: 14
truth_rate_hz: 30
room: {size: [6, 5], height: 3.0}
furniture:
  - {type: table, position: [4.8, 4.1], size: [1.2, 0.7, 0.75]}
cameras:
  - {id: cam0, sensor: kinect2, position: [0.15, 0.15, 2.6], look_at: [3.0, 2.5, 0.8]}
  - {id: cam1, sensor: kinect2, position: [5.85, 0.15, 2.6], look_at: [3.0, 2.5, 0.8], clock_offset_ms: -2.0}
  - {id: cam2, sensor: kinect2, position: [3.0, 4.85, 2.6], look_at: [3.0, 2.0, 0.8], clock_offset_ms: 1.5, rate_hz: 25}
people:
  - id: 1
    name: ann
    height_m: 1.66
    shirt: [200, 40, 40]
    start: [1.5, 1.5]
    heading_deg: 0
    script:
      - {walk: [[3.2, 1.8]], speed_mps: 1.0}
      - {fall: side}
      - {lie: 30}
  - id: 2
    name: ben
    height_m: 1.80
    shirt: [40, 120, 60]
    start: [4.5, 3.5]
    heading_deg: 180
    script:
      - {walk: [[1.5, 3.2], [2.0, 1.0], [4.5, 1.0]], speed_mps: 1.1}
      - {stand: 30}
