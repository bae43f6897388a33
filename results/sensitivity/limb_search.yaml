# The limb search each frame (`track --limb-search`) on hand fits a few degrees off (issue #10):
# the paper ladder with a Gaussian hand-fit error of sigma 2 and 5 deg on every rotation, hand fit
# refined or not, the search off and on. Outputs in limb_search/; the table is in docs/tracker.md
# ("The limb search each frame"). Reproduce (2.5 minutes on 2 cores, deterministic):
#   ./build/skiskill sweep results/sensitivity/limb_search.yaml --out results/sensitivity/limb_search --jobs 2
name: limb_search
ladder: ../../scenarios/paper/ladder.yaml
cells:
  - {init_error_rad: 0.035, region_weight: 1, refine_hand_fit: 0, limb_search: 0}
  - {init_error_rad: 0.035, limb_search: 1}
  - {init_error_rad: 0.035, refine_hand_fit: 1, limb_search: 0}
  - {init_error_rad: 0.035, refine_hand_fit: 1, limb_search: 1}
  - {init_error_rad: 0.087, refine_hand_fit: 0, limb_search: 0}
  - {init_error_rad: 0.087, limb_search: 1}
  - {init_error_rad: 0.087, refine_hand_fit: 1, limb_search: 0}
  - {init_error_rad: 0.087, refine_hand_fit: 1, limb_search: 1}
