# A 4-microphone square array, 0.1 m on a side, centred on the head, in the horizontal plane: an
# example of a bigger array for `srp_phat`. Unlike the head's pair it tells front from back, so it
# resolves azimuths over the full 0–360°. Head frame: x right, y ahead, z up; metres. Channel c is
# microphone c; the order runs counter-clockwise from the front left.
name: square_4
microphones:
  - {name: front_left, position: [-0.05, 0.05, 0.0]}
  - {name: back_left, position: [-0.05, -0.05, 0.0]}
  - {name: back_right, position: [0.05, -0.05, 0.0]}
  - {name: front_right, position: [0.05, 0.05, 0.0]}
