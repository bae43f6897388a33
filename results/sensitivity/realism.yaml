# The realism study (issue #10, item 7): one factor at a time away from the ideal case
# (perfect first pose, texture contrast 40 grey, no shading, 640x480, 30 fps, no JPEG),
# each with the region term on (weight 1, the default) and off (0); the hand-fit errors
# also with the hand fit refined against frame 0's silhouette. Frame rates 20 and 60 fps: below
# 16 fps the paper ladder is refused (expert A's tremor, up to 8 Hz, would alias in the truth
# itself). Paper ladder. Analysis: realism/README.md. Reproduce:
#   ./build/skiskill sweep results/sensitivity/realism.yaml --out results/sensitivity/realism
#   /usr/bin/python3 tools/realism_study.py results/sensitivity/realism \
#       --figure results/sensitivity/realism/figures/realism.png
name: realism
ladder: ../../scenarios/paper/ladder.yaml
cells:
  - {init_error_rad: 0, texture_contrast_grey: 40, lighting: 0, image_scale: 1, fps: 30, jpeg_quality: 0, region_weight: 1, refine_hand_fit: 0}
  - {region_weight: 0}
  - {init_error_rad: 0.035, region_weight: 1}
  - {init_error_rad: 0.035, region_weight: 0}
  - {init_error_rad: 0.035, region_weight: 1, refine_hand_fit: 1}
  - {init_error_rad: 0.087, region_weight: 1}
  - {init_error_rad: 0.087, region_weight: 0}
  - {init_error_rad: 0.087, region_weight: 1, refine_hand_fit: 1}
  - {init_error_rad: 0.175, region_weight: 1}
  - {init_error_rad: 0.175, region_weight: 0}
  - {init_error_rad: 0.175, region_weight: 1, refine_hand_fit: 1}
  - {texture_contrast_grey: 5, region_weight: 1}
  - {texture_contrast_grey: 5, region_weight: 0}
  - {texture_contrast_grey: 10, region_weight: 1}
  - {texture_contrast_grey: 10, region_weight: 0}
  - {texture_contrast_grey: 20, region_weight: 1}
  - {texture_contrast_grey: 20, region_weight: 0}
  - {lighting: 1, region_weight: 1}
  - {lighting: 1, region_weight: 0}
  - {image_scale: 0.25, region_weight: 1}
  - {image_scale: 0.25, region_weight: 0}
  - {image_scale: 0.5, region_weight: 1}
  - {image_scale: 0.5, region_weight: 0}
  - {image_scale: 0.75, region_weight: 1}
  - {image_scale: 0.75, region_weight: 0}
  - {fps: 20, region_weight: 1}
  - {fps: 20, region_weight: 0}
  - {fps: 60, region_weight: 1}
  - {fps: 60, region_weight: 0}
  - {jpeg_quality: 30, region_weight: 1}
  - {jpeg_quality: 30, region_weight: 0}
  - {jpeg_quality: 50, region_weight: 1}
  - {jpeg_quality: 50, region_weight: 0}
  - {jpeg_quality: 75, region_weight: 1}
  - {jpeg_quality: 75, region_weight: 0}
  - {jpeg_quality: 100, region_weight: 1}
  - {jpeg_quality: 100, region_weight: 0}
