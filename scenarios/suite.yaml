# The default scenario suite: what scripts/run flies. Paths are relative to this
# file. Short variants for the tests live under tests/data/, not here.
scenarios:
  - hover.yaml
  - waypoints.yaml
  - tree_approach.yaml
  - thrown_box.yaml
  - side_threat.yaml
  - forest.yaml
  - noisy_tree.yaml
