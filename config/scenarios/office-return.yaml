scenario: office-return
description: 3 Kinect v2 in a 6x5 m room; 3 people, two of whom leave for 15-20 s and come back (face re-identification), 60 s
seed: 23
duration_s: 60
truth_rate_hz: 30
room: {size: [6, 5], height: 2.8}
furniture:
  - {type: table, position: [3.0, 2.6], size: [1.2, 0.7, 0.75]}
cameras:
  - {id: cam0, sensor: kinect2, position: [0.15, 0.15, 2.2], look_at: [3.0, 2.5, 1.2], clock_offset_ms: 1.5}
  - {id: cam1, sensor: kinect2, position: [5.85, 0.15, 2.2], look_at: [3.0, 2.5, 1.2], clock_offset_ms: -2.0}
  - {id: cam2, sensor: kinect2, position: [3.0, 4.85, 2.2], look_at: [3.0, 1.5, 1.2], clock_offset_ms: 0.5, rate_hz: 25}
people:
  - id: 1
    name: alice
    height_m: 1.68
    shirt: [200, 40, 40]
    trousers: [40, 40, 90]
    start: [1.2, 1.2]
    heading_deg: 0
    script:
      - {walk: [[4.6, 1.2], [4.6, 3.8], [1.5, 3.8], [1.2, 1.4]], speed_mps: 1.0}
      - {walk: [[5.6, 0.8]], speed_mps: 1.2}
      - {leave: 20}
      - {walk: [[4.0, 1.4], [1.4, 1.4], [1.4, 3.3], [4.4, 3.4]], speed_mps: 1.0}
      - {stand: 3}
      - {walk: [[2.0, 1.8]], speed_mps: 0.9}
  - id: 2
    name: bob
    height_m: 1.84
    girth: 1.15
    shirt: [40, 120, 60]
    trousers: [60, 50, 40]
    start: [4.8, 3.8]
    heading_deg: 180
    script:
      - {walk: [[1.5, 3.6], [1.2, 1.5], [4.2, 1.2]], speed_mps: 1.0}
      - {gesture: 3}
      - {leave: 15}
      - {walk: [[1.6, 3.4], [4.6, 3.2], [4.6, 1.4], [2.2, 1.0]], speed_mps: 1.0}
      - {stand: 4}
  - id: 3
    name: carol
    height_m: 1.57
    shirt: [230, 200, 60]
    trousers: [30, 30, 30]
    start: [3.0, 4.0]
    heading_deg: -90
    script:
      - {walk: [[1.0, 2.4], [3.0, 0.9], [5.0, 2.4], [3.0, 4.0]], speed_mps: 0.8}
      - {walk: [[1.0, 2.4], [3.0, 0.9], [5.0, 2.4], [3.0, 4.0]], speed_mps: 0.8}
      - {walk: [[2.0, 4.0]], speed_mps: 0.8}
      - {gesture: 4}
      - {stand: 20}
