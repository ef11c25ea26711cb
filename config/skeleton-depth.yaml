# The main job with skeletons from depth alone (docs/skeleton-depth.md): every camera node labels
# the body parts of each person its depth people detector finds and sends the joints to the
# master's skeleton tracker. No 2D estimator runs: this works in the dark.
#   percept demo --scenario dark-2cam --config config/skeleton-depth.yaml
skeleton:
  source: depth
