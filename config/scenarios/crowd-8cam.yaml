scenario: crowd-8cam
description: 8 Kinect v2 around a 12x10 m hall, 12 people walking at random, 60 s
seed: 23
duration_s: 60
room: {size: [12, 10], height: 3.5}
furniture:
  - {type: table, position: [6.0, 5.0], size: [2.0, 1.0, 0.75]}
  - {type: box, position: [2.5, 7.5], size: [0.8, 0.8, 1.2]}
  - {type: box, position: [9.5, 2.5], size: [0.8, 0.8, 1.2]}
cameras:
  - {id: cam0, position: [0.15, 0.15, 3.0], look_at: [4.0, 3.5, 0.9], clock_offset_ms: 1.5}
  - {id: cam1, position: [6.0, 0.15, 3.0], look_at: [6.0, 4.0, 0.9], clock_offset_ms: -2.0}
  - {id: cam2, position: [11.85, 0.15, 3.0], look_at: [8.0, 3.5, 0.9], clock_offset_ms: 0.5}
  - {id: cam3, position: [11.85, 5.0, 3.0], look_at: [8.0, 5.0, 0.9], clock_offset_ms: 3.0, rate_hz: 25}
  - {id: cam4, position: [11.85, 9.85, 3.0], look_at: [8.0, 6.5, 0.9], clock_offset_ms: -1.0}
  - {id: cam5, position: [6.0, 9.85, 3.0], look_at: [6.0, 6.0, 0.9], clock_offset_ms: 2.5, drop_rate: 0.02}
  - {id: cam6, position: [0.15, 9.85, 3.0], look_at: [4.0, 6.5, 0.9], clock_offset_ms: -3.0}
  - {id: cam7, position: [0.15, 5.0, 3.0], look_at: [4.0, 5.0, 0.9], clock_offset_ms: 0.0, rate_hz: 25}
people:
  - random: 12
