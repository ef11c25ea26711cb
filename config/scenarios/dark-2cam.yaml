scenario: dark-2cam
description: a dark 7x5 m room seen by 2 Kinect v2 (depth and IR only), 3 people walking, 60 s
seed: 41
duration_s: 60
lights: false
room: {size: [7, 5], height: 2.8}
furniture:
  - {type: table, position: [5.0, 3.8], size: [1.4, 0.8, 0.75]}
  - {type: sofa, position: [1.0, 4.3], size: [0.8, 1.8, 0.85], yaw_deg: -90}
cameras:
  - {id: cam0, position: [0.15, 0.15, 2.5], look_at: [3.5, 2.5, 0.9], clock_offset_ms: 1.0}
  - {id: cam1, position: [6.85, 0.15, 2.5], look_at: [3.5, 2.5, 0.9], clock_offset_ms: -2.0}
people:
  - random: 3
