# The microphones of this recording (the format of config/arrays/): head frame, metres.
name: robot_head
microphones:
  - {name: left, position: [-0.0675, 0.0, 0.0]}
  - {name: right, position: [0.0675, 0.0, 0.0]}
