# A KSERA scenario of the seed's Table 1 (001, algorithms.md B7): the target walks to the armchair, sits for 19 s (the head 0.4 m lower, legs forward), stands up and walks on.
# Difficulty is fixed here before anything is tuned on it (issue 6) and written to conditions.json.
scene: ksera_moving_sitting
doc: "the target walks to the armchair, sits for 19 s (the head 0.4 m lower, legs forward), stands up and walks on"
seed: 102
duration: 60
room: {size: [6, 5, 3]}
# A fish-eye lens in the ceiling's centre sees the whole room (the seed's set-up): equidistant
# projection, 250 px per radian: the floor fills the image; a head 1.3 m below the lens is in view
# up to 1.8 m from the centre along y and 4 m along x.
ceiling_camera:
  image_size: [640, 480]
  fps: 15
  height: 2.9
  intrinsics: {fx: 250, fy: 250, cx: 319.5, cy: 239.5}
  fisheye: [0, 0, 0, 0]
floor: {texture: board, tile: 1.2}
lighting: day
furniture:
  - {name: table, position: [1.6, 3.6], size: [1.2, 0.8], height: 0.74, colour: [150, 105, 65]}
  - {name: sofa, position: [4.6, 0.7], size: [1.9, 0.8], height: 0.45, colour: [70, 90, 120]}
  - {name: armchair, position: [4.9, 3.9], yaw: 20, size: [0.8, 0.8], height: 0.45, colour: [120, 60, 50]}
  - {name: rug, shape: round, position: [3.0, 2.4], size: [1.8, 1.3], height: 0.01, colour: [160, 150, 120]}
people:
  - name: elderly_person
    target: true
    appearance: {clothing: [40, 70, 150], height: 1.68}
    trajectory:
      - {t: 0, position: [1.2, 2.0], facing: 0}
      - {t: 3, position: [1.2, 2.0]}
      - {t: 10, position: [3.6, 2.4]}
      - {t: 16, position: [4.75, 3.55]}
      - {t: 17, position: [4.75, 3.55], facing: 200}
      - {t: 19, position: [4.75, 3.55], facing: 200, posture: sitting}
      - {t: 38, position: [4.75, 3.55], facing: 200, posture: sitting}
      - {t: 40, position: [4.75, 3.55], facing: 200}
      - {t: 47, position: [2.2, 2.8]}
      - {t: 53, position: [1.6, 1.6]}
      - {t: 60, position: [1.6, 1.6], facing: 90}
# The robot drives from its corner toward the middle of the room: a velocity schedule (m/s, rad/s).
robot:
  start: {x: 0.8, y: 0.8, heading: 30}
  commands:
    - {t: 0, speed: 0}
    - {t: 4, speed: 0.15, turn_rate: 0}
    - {t: 14, speed: 0.12, turn_rate: 0.12}
    - {t: 24, speed: 0, turn_rate: 0.3}
    - {t: 27, speed: 0.1, turn_rate: 0}
    - {t: 37, speed: 0}
conditions: {scenario: moving_and_sitting, difficulty: 'posture change: 19 s sitting still in the armchair (no motion cue), standing up and walking', lighting: day}
