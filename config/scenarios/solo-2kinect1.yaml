scenario: solo-2kinect1
description: two Kinect v1 (640x480 structured light) at 2.0 and 2.4 m on adjacent walls of a 5.5x4.5 m room watch one person walking, gesturing, bending and standing, 30 s
seed: 71
duration_s: 30
room: {size: [5.5, 4.5], height: 2.8}
furniture:
  - {type: table, position: [4.6, 3.8], size: [1.0, 0.6, 0.75]}
cameras:
  - {id: k0, sensor: kinect1, position: [0.15, 0.15, 2.0], look_at: [2.7, 2.2, 1.0], clock_offset_ms: 2.5}
  - {id: k1, sensor: kinect1, position: [0.15, 4.35, 2.4], look_at: [2.7, 2.0, 0.9], clock_offset_ms: -3.0}
people:
  - id: 1
    name: hana
    height_m: 1.62
    girth: 1.05
    shirt: [150, 60, 180]
    trousers: [40, 40, 60]
    start: [3.8, 1.2]
    heading_deg: 150
    script:
      - {walk: [[2.0, 2.0], [2.4, 3.4]], speed_mps: 1.0}
      - {gesture: 3}
      - {walk: [[3.8, 3.0]], speed_mps: 0.8}
      - {stand: 2}
      - {walk: [[3.2, 1.4], [1.6, 1.6]], speed_mps: 1.2}
      - {bend: 3}
      - {walk: [[2.8, 2.6]], speed_mps: 0.9}
      - {gesture: 4}
      - {walk: [[4.0, 2.2], [2.2, 1.0]], speed_mps: 1.1}
