# The ceiling camera of the KSERA presets (config/scenes/ksera_*.yaml; conventions.md "Frames and angles"):
# 640×480, an equidistant fish-eye of 250 px per radian, 2.9 m above the centre (3, 2.5) of a 6 × 5 m room,
# looking straight down, image not mirrored (u along +x, v along −y). Recordings carry their own copy.
camera: ceiling
image_size: [640, 480]
intrinsics: {fx: 250, fy: 250, cx: 319.5, cy: 239.5}
distortion: {model: fisheye, coefficients: [0, 0, 0, 0]}
mounting: {height: 2.9, position: [3, 2.5]}
