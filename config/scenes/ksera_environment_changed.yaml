# A KSERA scenario of the seed's Table 1 (001, algorithms.md B7): the table and the armchair are moved twice while the target walks (the background model must adapt).
# Difficulty is fixed here before anything is tuned on it (issue 6) and written to conditions.json.
scene: ksera_environment_changed
doc: "the table and the armchair are moved twice while the target walks (the background model must adapt)"
seed: 103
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
floor: {texture: aloe, tile: 1.2}
lighting: day
furniture:
  - {name: table, position: [1.6, 3.6], size: [1.2, 0.8], height: 0.74, colour: [150, 105, 65], moves: [{t: 20, position: [2.2, 4.0], yaw: 25}, {t: 40, position: [1.3, 3.2], yaw: 90}]}
  - {name: sofa, position: [4.6, 0.7], size: [1.9, 0.8], height: 0.45, colour: [70, 90, 120]}
  - {name: armchair, position: [4.9, 3.9], yaw: 20, size: [0.8, 0.8], height: 0.45, colour: [120, 60, 50], moves: [{t: 20, position: [5.2, 2.5], yaw: 80}, {t: 40, position: [4.4, 4.2], yaw: -10}]}
  - {name: rug, shape: round, position: [3.0, 2.4], size: [1.8, 1.3], height: 0.01, colour: [160, 150, 120]}
people:
  - name: elderly_person
    target: true
    appearance: {clothing: [40, 70, 150], height: 1.68}
    trajectory:
      - {t: 0, position: [1.2, 2.0], facing: 0}
      - {t: 3, position: [1.2, 2.0]}
      - {t: 9, position: [4.0, 1.8]}
      - {t: 15, position: [4.2, 3.4]}
      - {t: 22, position: [2.4, 3.0]}
      - {t: 30, position: [1.4, 1.6]}
      - {t: 36, position: [3.2, 1.4]}
      - {t: 44, position: [4.4, 2.8]}
      - {t: 52, position: [2.0, 2.6]}
      - {t: 60, position: [3.0, 2.0]}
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
conditions: {scenario: environment_changed, difficulty: 'two pieces of furniture moved at 20 s and 40 s', lighting: day}
