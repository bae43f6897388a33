# Which real-clip conditions the brightness-change mark (docs/tracker.md, "Brightness change")
# tells apart from the frames the intervals were calibrated on: the realism study's factors one at
# a time, the default tracker (region weight 1; hand fits refined), paper ladder. Reproduce (75 s):
#   ./build/skiskill sweep results/sensitivity/brightness_mark.yaml --out results/sensitivity/brightness_mark
name: brightness_mark
ladder: ../../scenarios/paper/ladder.yaml
cells:
  - {init_error_rad: 0, texture_contrast_grey: 40, lighting: 0, image_scale: 1, fps: 30, jpeg_quality: 0, region_weight: 1, refine_hand_fit: 0}
  - {init_error_rad: 0.035, refine_hand_fit: 1}
  - {init_error_rad: 0.087, refine_hand_fit: 1}
  - {texture_contrast_grey: 10}
  - {texture_contrast_grey: 20}
  - {lighting: 1}
  - {image_scale: 0.5}
  - {image_scale: 0.75}
  - {fps: 20}
  - {jpeg_quality: 50}
  - {jpeg_quality: 75}
