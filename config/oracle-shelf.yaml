# The oracle calibrated on a real detector: OpenPose BODY_25 on the Shelf benchmark (5 views,
# 1032x776, people ~420 px tall), its detections grouped per view by percept, against the 3D
# ground truth projected into each camera. Source of every number: docs/detector-shelf.md, made
# by `percept eval shelf --data ../shared/data/shelf_4dassoc --detector-behaviour`.
#
#   percept eval --config config/oracle-shelf.yaml --duration 0 --out docs/results-oracle-shelf.md
#
# Not measured there, kept from config/pipeline.yaml: occluded joints (the truth has no
# per-view visibility; the measured misses include occlusions, so misses of visible joints are
# somewhat overstated here), phantom people (the fourth person in Shelf is not in the truth),
# latency. The face joints (not in the truth) take the shoulders' spread.
oracle:
  pixel_sigma_px: 0.0              # the noise is all relative to the person's size
  relative_sigma: [0.0259, 0.0259, 0.0259, 0.0259, 0.0259, 0.0242, 0.0275, 0.0202, 0.0237, 0.0300, 0.0286, 0.0376, 0.0417, 0.0255, 0.0246, 0.0198, 0.0192]
  miss_probability: 0.0874         # joints of a matched person not reported (all 12 body joints)
  gross_error_probability: 0.0217  # reported more than 0.1 of the person's height off ...
  gross_error_rel: 0.1584          # ... by this much on average
  swap_probability: 0.0101         # whole left/right swaps of a matched person
  person_miss_probability: 0.0495  # a person in view (>= 8 of 12 joints inside) with no skeleton
