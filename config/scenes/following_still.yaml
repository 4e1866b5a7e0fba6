# Speaker following (issue 9): the speaker stands still at 70° and talks with short pauses for
# twelve seconds. The head turns to them once and must then stay (no oscillation).
# Fixed before anything was tuned on it; a change of difficulty is its own commit with its reason.
# `percept simulate config/scenes/following_still.yaml --out rec/following_still`
scene: following_still
doc: "speaker standing still at 70° and talking; living room by day"
seed: 93
duration: 14.0
room: {size: [6.0, 5.0, 3.0], t60: 0.4}
head: {position: [3.0, 1.5, 1.2], yaw: 0}
microphones: {preset: robot_head}
camera: {image_size: [640, 480], fps: 30, horizontal_fov: 60}
lighting: day
background: {image: home}
people:
  - name: speaker
    target: true
    position: {azimuth: 70, distance: 1.5}
    appearance: {face: voc_2008_001009_0}
    utterances:
      - {start: 1.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
      - {start: 4.6, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0002.wav}
      - {start: 8.9, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0006.wav}
noise:
  - {type: diffuse, spectrum: pink, snr_db: 25}
  - {type: sensor, snr_db: 30}
conditions: {split: test, motion: still}
