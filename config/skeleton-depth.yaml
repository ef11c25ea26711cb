# The main job with skeletons from depth alone (docs/skeleton-depth.md): every camera node labels
# the body parts of each person its depth people detector finds and sends the joints to the
# master's skeleton tracker, with the person's points; the master also fuses each person's points
# of all the cameras into one frontal virtual image and gives the tracker that skeleton too. No
# 2D estimator runs: this works in the dark. For percept node / percept master, set fuse: false.
#   percept demo --scenario dark-2cam --config config/skeleton-depth.yaml
skeleton:
  source: depth
  fuse: true
