scenario: home-patrol
description: a robot with one Kinect v2 patrols a furnished 10x8 m flat; 4 people lie on the floor; clutter
seed: 37
duration_s: 300
lights: true
room: {size: [10, 8], height: 2.7}
furniture:
  # Interior walls with door gaps: a living room (left), a bedroom (top right), a kitchen (bottom right).
  - {type: wall, position: [5.0, 1.6], size: [0.1, 3.2, 2.7]}
  - {type: wall, position: [5.0, 6.6], size: [0.1, 2.8, 2.7]}
  - {type: wall, position: [8.0, 4.0], size: [4.0, 0.1, 2.7]}
  - {type: sofa, position: [1.0, 6.5], size: [0.9, 2.0, 0.85], yaw_deg: 0}
  - {type: table, position: [2.5, 3.0], size: [1.2, 0.8, 0.45]}
  - {type: cabinet, position: [0.3, 1.0], size: [0.5, 1.4, 1.8]}
  - {type: box, position: [8.8, 7.0], size: [2.0, 1.6, 0.55]}
  - {type: cabinet, position: [6.0, 7.7], size: [1.0, 0.5, 1.9]}
  - {type: table, position: [8.5, 1.8], size: [1.4, 0.9, 0.75]}
  - {type: chair, position: [7.6, 1.8], size: [0.45, 0.45, 0.9], yaw_deg: 0}
  - {type: chair, position: [9.4, 1.8], size: [0.45, 0.45, 0.9], yaw_deg: 180}
  - {type: cabinet, position: [9.7, 0.3], size: [0.6, 0.6, 0.9]}
  - {type: glass, position: [3.5, 7.95], size: [2.0, 0.02, 1.4], base_z: 0.8}
clutter: {count: 15, seed: 5, max_size: 0.45}
robot:
  patrol: [[3.8, 1.2], [3.8, 4.2], [5.5, 4.3], [6.0, 6.0], [7.0, 6.6], [6.0, 6.0], [5.5, 4.3], [5.6, 2.6],
           [6.2, 1.2], [5.6, 2.6], [5.5, 4.3], [3.8, 4.2], [1.6, 4.4], [3.8, 4.2]]
  speed_mps: 0.4
  turn_rate: 0.7
  drift_per_m: 0.01
cameras:
  - {id: head, sensor: kinect2, mount: robot, position: [0.1, 0.0, 1.1], look_at: [2.0, 0.0, 0.1], rate_hz: 15}
people:
  - {id: 1, name: ann, height_m: 1.62, start: [1.8, 1.8], heading_deg: 30, script: [{fall: back}, {lie: 400}]}
  - {id: 2, name: ben, height_m: 1.80, start: [4.0, 6.6], heading_deg: -90, script: [{fall: front}, {lie: 400}]}
  - {id: 3, name: cid, height_m: 1.70, start: [8.0, 5.2], heading_deg: 0, script: [{fall: side}, {lie: 400}]}
  - {id: 4, name: dot, height_m: 1.55, start: [7.0, 3.2], heading_deg: 180, script: [{fall: curled}, {lie: 400}]}
