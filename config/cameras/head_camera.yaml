# The robot head's camera (conventions.md "Frames and angles"): 640×480, 60° horizontal field of view,
# square pixels, principal point centred, no distortion, looking straight ahead along the head's +y
# axis. Column u maps to head-frame azimuth θ = 90° + atan((cx − u)/fx), fx = 320/tan(30°) ≈ 554.26,
# so the image spans about 60°–120° (bins 6–11 of the 18-bin histogram). A recording folder carries
# its own `head_camera.yaml`; this file is the default (percept::CameraModel::load reads it).
camera: head
image_size: [640, 480]
horizontal_fov_deg: 60
distortion: {model: none}
mounting: {position: [0, 0, 0], yaw_deg: 0, pitch_deg: 0}
