# A 4-microphone square array, 0.135 m on a side, centred on the head, in the horizontal plane: the
# simulator's `preset: square_4` (docs/scenes.md) and an example of a bigger array for `srp_phat`.
# Unlike the head's pair it tells front from back, so it resolves azimuths over the full 0–360°.
# Head frame: x right, y ahead, z up; metres. Channel c is microphone c: front left, front right,
# back right, back left, so channels 0 and 1 are a left-right pair like the head's.
name: square_4
microphones:
  - {name: front_left, position: [-0.0675, 0.0675, 0.0]}
  - {name: front_right, position: [0.0675, 0.0675, 0.0]}
  - {name: back_right, position: [0.0675, -0.0675, 0.0]}
  - {name: back_left, position: [-0.0675, -0.0675, 0.0]}
