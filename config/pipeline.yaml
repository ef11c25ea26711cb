# The main job's configuration (percept demo / run / eval --config FILE).
# Every key is optional; the values below are the defaults. An unknown key or a bad value is an
# error that names the file, the line and the key. See docs/pipeline.md; every key, with what it
# allows, is in docs/config.md. Written by `percept config show` (tests hold it to the defaults).

# The 2D pose estimator of every camera node: oracle (the ground truth of a simulation or of a
# recording that has it, with the error model below), or a real CNN on color images: movenet
# (MoveNet MultiPose, the better on real photos: docs/results-pose2d.md) or posenet.
estimator: oracle

oracle:                            # the ground truth's error model (estimator: oracle)
  pixel_sigma_px: 2.0              # Gaussian noise on every reported joint
  miss_probability: 0.05           # a visible joint is not reported
  occluded_report_probability: 0.3  # an occluded joint is still reported (a CNN's guess) ...
  occluded_sigma_px: 8.0           # ... with this much noise
  swap_probability: 0.02           # a person's left and right sides swapped in a frame
  false_detections_per_frame: 0.02  # mean of a Poisson number of phantom people per frame
  # per joint (COCO-17 order), x person height (config/oracle-shelf.yaml: measured on Shelf)
  relative_sigma: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
  gross_error_probability: 0.0     # a reported joint far off ...
  gross_error_rel: 0.2             # ... by this fraction of the person's height
  person_miss_probability: 0.0     # a whole person not detected in a view
  min_joints: 4                    # people with fewer reported joints are not detected
  latency_s: 0.0                   # a result reaches the master this long after capture ...
  latency_step_s: 0.0              # ... plus i times this for camera i (network order)
  seed: 1                          # the error stream: one seed, one sequence of errors

posenet:                           # PoseNet (estimator: posenet)
  model: human-models/posenet.json  # found in models/ (scripts/fetch-models.sh)
  input_sizes: [385]               # several sizes: multi-scale, duplicates merged (duplicate_oks)
  pose_score_threshold: 0.25       # poses below are dropped
  keypoint_score_threshold: 0.3    # joints below are kept but marked invalid
  max_poses: 10                    # at most this many people a frame
  threads: 0                       # OpenCV threads, for the whole process (not per node); 0: OpenCV's default
  letterbox: true                  # keep the aspect (pad); false squashes the frame to the square input
  duplicate_oks: 0.5               # a pose this similar (OKS) to a stronger one, or its mirror, is dropped

movenet:                           # MoveNet MultiPose (estimator: movenet)
  model: human-models/movenet-multipose.json  # found in models/ (scripts/fetch-models.sh)
  input_size: 384                  # the input's longer side; the aspect is kept
  pose_score_threshold: 0.03       # people below are dropped (chosen on the face-api photos)
  keypoint_score_threshold: 0.3    # joints below are kept but marked invalid
  threads: 0                       # OpenCV threads, for the whole process; 0: OpenCV's default
  duplicate_oks: 0.5               # a pose this similar (OKS) to a stronger one, or its mirror, is dropped

lift:                              # 2D joint -> 3D (seed thesis Eq. 4.2-4.4)
  radius_px: 4.0                   # epsilon: median of the valid depths in this disc
  min_depth_m: 0.3                 # depths outside [min, max] are invalid
  max_depth_m: 12.0
  min_valid: 3                     # fewer valid depths: the joint is missing (never guessed)
  pixel_sigma_px: 2.0              # 2D uncertainty of a joint with score 1 (grows as 1/score)
  prefer_near: true                # on a depth edge, the median of the nearer surface
  edge_gap_m: 0.15                 # a gap this wide in the sorted depths is an edge
  max_depth_from_median_m: 0.8     # joints this far in depth from the skeleton's median are dropped
  axial_model_sigma_m: 0.06        # joint-centre-behind-surface error added to the axial sigma
  # skin-to-joint-centre offset along the ray, per joint (COCO-17 order, then chest)
  surface_offset_m: [0, 0, 0, 0, 0, 0.05, 0.05, 0.04, 0.04, 0.03, 0.03, 0.08, 0.08, 0.05, 0.05, 0.04, 0.04, 0]

triangulation:                     # cameras without depth: joints triangulated across views
  cauchy_scale_px: 8.0             # robust weight w = 1 / (1 + (e / c)^2)
  pixel_sigma_px: 3.0              # 2D noise of a joint with score 1 (for the covariance)
  max_error_px: 25.0               # views reprojecting farther after refinement are dropped
  sync_window_s: 0.05              # 2D views this close in time are triangulated together
  association_gate_m: 0.15         # views are one person when their joints' rays pass this close (median)

node:
  min_joints: 4                    # lifted skeletons with fewer 3D joints are not sent
  queue_depth: 4                   # frames waiting per node before the source waits

detect:                            # people detection in each depth camera's cloud (docs/detect.md)
  enabled: true                    # nodes detect people; the master tracks them (people_tracks)
  voxel_size_m: 0.06               # voxel grid
  ground_margin_m: 0.12            # points this close to the floor are ground
  max_range_m: 10.0                # farther points are ignored
  cluster_tolerance_m: 0.12        # Euclidean clustering distance
  min_points: 30                   # voxels in a person
  max_points: 5000                 # voxels in a cluster (larger ones are dropped)
  min_height_m: 1.3                # person height limits
  max_height_m: 2.3
  min_width_m: 0.1                 # horizontal extent limits of a person
  max_width_m: 2.0
  min_thickness_m: 0.02            # flatter footprints are walls, doors, panels
  heads_min_distance_m: 0.3        # two heads in one cluster are at least this far apart
  min_confidence: 0.0              # HOG + SVM score threshold
  max_candidates: 100              # more person-sized candidates in a frame: clutter, no detections
  classifier_color: percept/person_hog_color.yaml  # model folders; "" for no classifier
  classifier_ir: percept/person_hog_ir.yaml  # for cameras with depth + IR and no color

skeleton:                          # where skeletons come from (docs/skeleton-depth.md)
  source: rgb                      # rgb: the 2D estimator, lifted; depth: the depth-only skeleton of
                                   # every detected person (no 2D estimator); both: depth skeletons
                                   # where no RGB skeleton covers a detected person (the dark)
  forest: percept/body_parts_forest.bpf  # the body-part forest, in the model folders
  stride: 1                        # the forest labels every n-th pixel
  min_joints: 6                    # fewer joints found: no depth skeleton
  hole_fill_px: 3                  # virtual image holes filled from valid pixels this close
  icp: true                        # fused views are registered by ICP (multi-view path)
  max_footprint_sigma_m: 0.45      # a wider footprint is not one person: refused
  fuse: false                      # also fuse each person's points of all cameras at the master
                                   # (the multi-view skeleton at the depth level; one-process runs)

people_tracker:                    # the master's people tracker (GNN + constant-velocity Kalman)
  gate_probability: 0.999          # chi-square gate (2 dof) on the Mahalanobis distance
  acceleration_sigma: 1.5          # m/s^2, white-noise acceleration
  position_sigma_m: 0.08           # detection noise at the camera ...
  position_sigma_per_m: 0.02       # ... plus this per metre of range
  height_sigma_m: 0.05
  confirm_hits: 3                  # detections before a track is reported
  confirm_window_s: 1.0            # ... within this time
  timeout_s: 2.0                   # a track unseen this long is removed ...
  report_timeout_s: 0.5            # ... and reported only while seen within this
  new_track_min_distance_m: 0.5    # unmatched detections this close to a track start none

tracker:                           # the master's multi-view skeleton tracker
  gate_chi2: 25.9                  # association gate, chi-square 3 dof (p = 0.99999)
  confirm_hits: 3                  # detections before a track is reported
  confirm_views: 3                 # ... or at once when first triangulated from this many views (0: off)
  timeout_s: 1.0                   # a confirmed track unseen this long is removed ...
  tentative_timeout_s: 0.3         # ... a tentative one this long
  reacquire_timeout_s: 10.0        # a removed track's id is remembered this long ...
  reacquire_distance_m: 1.0        # ... and given back to a new track confirmed this close
  default_joint_sigma_m: 0.03      # for joints that come without a usable covariance
  association_sigma_m: 0.08        # spread of a skeleton's centroid residual (association R)
  min_joints_to_start: 8           # partial skeletons update tracks but do not start them
  new_track_min_distance_m: 0.5    # nor start one this close to an existing track
  merge_distance_m: 0.2            # two tracks this close (median joint distance) are merged
  joint_report_timeout_s: 0.3      # joints unmeasured longer are not reported
  min_reported_joints: 4           # tracks with fewer current joints coast unreported
  fallen_height_m: 0.6             # a track whose highest joint is below this is flagged fallen; 0: off
  min_measurement_sigma_m: 0.02    # added to every joint measurement's sigma (model error)
  joint_gate_chi2: 16.27           # a joint measurement this far from its prediction is an outlier ...
  reinit_after_rejections: 5       # ... unless this many come in a row: the joint filter restarts
  centroid_accel_variance: 2.0     # m^2/s^4, constant-velocity process noise of the centroid
  joint_accel_variance: 8.0        # m^2/s^4, of each joint's UKF (limbs accelerate more)
  extremity_accel_scale: 2.0       # wrists and ankles: that times 2 (chosen on the RGB-only simulator, checked on Shelf)
  bearing_update: true             # RGB-only cameras: update joints with each view's pixel (bearing-only UKF) ...
  bearing_pixel_sigma_px: 3.0      # ... of this noise at score 1 (grows as 1/score) ...
  bearing_gate_chi2: 13.82         # ... gated per view (2 dof, p = 0.999); false: with the triangulated joint
  bearing_single_view_s: 0.3       # a joint one view sees takes its bearing this long after its last triangulation
  joint_output: ukf                # what tracks.jsonl reports per joint: ukf, or alpha_beta (seed Algorithm 2)
  alpha: 0.5                       # the alpha-beta filter's gains
  beta: 0.16666666666666666        # alpha^2 / (2 - alpha), the Benedict-Bordner pair

faces:                             # re-identification by face in the master (docs/reid.md)
  enabled: true                    # faces the nodes send are put on tracks and identified
  head_gate_m: 0.3                 # a face goes to the track whose head is nearest, within this
  gallery: ""                      # a gallery of named people (percept faces enroll); "": learn online only
  save_gallery: false              # at the end, write every identity (named and learnt) back to the gallery
  likelihood: ""                   # a likelihood file (percept faces fit-likelihood); "": the shipped one
  accept_probability: 0.95         # a track takes an identity above this posterior (seed Sec. 5.2.5)
  new_person_weight: 1.0           # c of Eq. 5.5: larger makes "a new person" likelier
  detect_rate_hz: 5.0              # movenet/posenet on RGB-D cameras: real faces looked for at most this often; 0: never
  detector: ssd                    # face detector in head regions: ssd (face-api's SSD MobileNet v1) or hog (dlib's)

master:
  reorder_window_s: 0.1            # inputs are held this long and released in stamp order
  camera_timeout_s: 1.0            # a camera silent this long counts as stopped
  max_stamp_jump_s: 5.0            # a forward jump larger than this is counted and dropped
  deterministic: false             # one thread, frames in order (tests); threaded runs give the same result
