scenario: office-4cam
description: 4 Kinect v2 high on the walls of an 8x6 m office, 3 people walking, 60 s
seed: 11
duration_s: 60
truth_rate_hz: 30
room: {size: [8, 6], height: 3.0}
furniture:
  - {type: table, position: [5.6, 4.6], size: [1.6, 0.8, 0.75]}
  - {type: chair, position: [5.2, 3.85], size: [0.45, 0.45, 0.9], yaw_deg: 90}
  - {type: chair, position: [6.0, 3.85], size: [0.45, 0.45, 0.9], yaw_deg: 90}
  - {type: cabinet, position: [0.35, 3.0], size: [0.5, 1.2, 1.1]}
  - {type: sofa, position: [2.0, 5.45], size: [0.8, 1.9, 0.85], yaw_deg: -90}
  - {type: glass, position: [7.0, 1.4], size: [0.02, 1.6, 1.8], base_z: 0.2}
cameras:
  - {id: cam0, sensor: kinect2, position: [0.15, 0.15, 2.6], look_at: [4.0, 3.0, 0.9], clock_offset_ms: 2.0}
  - {id: cam1, sensor: kinect2, position: [7.85, 0.15, 2.6], look_at: [4.0, 3.0, 0.9], clock_offset_ms: -3.5}
  - {id: cam2, sensor: kinect2, position: [7.85, 5.85, 2.6], look_at: [4.0, 3.0, 0.9], clock_offset_ms: 1.0, rate_hz: 25}
  - {id: cam3, sensor: kinect2, position: [0.15, 5.85, 2.6], look_at: [4.0, 3.0, 0.9], clock_offset_ms: -0.5, drop_rate: 0.02}
people:
  - id: 1
    name: alice
    height_m: 1.68
    shirt: [200, 40, 40]
    trousers: [40, 40, 90]
    start: [1.5, 1.0]
    heading_deg: 0
    script:
      - {walk: [[6.2, 1.0], [6.2, 2.8], [2.0, 2.8]], speed_mps: [1.3, 0.9, 1.1]}
      - {gesture: 3}
      - {walk: [[2.0, 1.2], [4.5, 1.5]], speed_mps: 1.0}
      - {stand: 2}
      - {walk: [[4.5, 3.5], [1.5, 4.0], [1.5, 1.0]], speed_mps: 1.2}
      - {walk: [[6.5, 1.2], [3.6, 1.6]], speed_mps: 1.4}
      - {stand: 3}
      - {walk: [[3.0, 4.2], [1.2, 2.0]], speed_mps: 0.9}
  - id: 2
    name: bob
    height_m: 1.84
    girth: 1.15
    shirt: [40, 120, 60]
    trousers: [60, 50, 40]
    start: [6.8, 5.0]
    heading_deg: 180
    script:
      - {walk: [[4.0, 4.0], [4.0, 2.0], [3.0, 1.5]], speed_mps: 1.1}
      - {bend: 2}
      - {walk: [[5.2, 3.3]], speed_mps: 0.8}
      - {sit: 8}
      - {walk: [[6.8, 2.0], [7.2, 4.8], [3.5, 3.2]], speed_mps: 1.2}
      - {gesture: 4}
      - {walk: [[5.0, 1.0], [2.5, 2.0], [4.5, 3.0]], speed_mps: 1.0}
  - id: 3
    name: carol
    height_m: 1.57
    shirt: [230, 200, 60]
    trousers: [30, 30, 30]
    start: [3.5, 0.6]
    heading_deg: 90
    script:
      - {walk: [[3.5, 4.5], [6.5, 4.0]], speed_mps: 1.0}
      - {walk: [[7.5, 0.5]], speed_mps: 1.3}
      - {leave: 6}
      - {walk: [[5.5, 2.5], [2.5, 3.5], [1.2, 1.6]], speed_mps: 1.1}
      - {stand: 2}
      - {walk: [[4.2, 1.2], [6.0, 2.6], [4.2, 4.8]], speed_mps: 1.2}
