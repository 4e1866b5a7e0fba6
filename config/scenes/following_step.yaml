# Speaker following (issue 9): the speaker talks at 60° (to the robot's front right), walks in
# silence to 115° (front left), and talks again there. The head must point at each position within
# 3 s of the first words there. Fixed before anything was tuned on it; a change of difficulty is its
# own commit with its reason.
# `percept simulate config/scenes/following_step.yaml --out rec/following_step`
scene: following_step
doc: "speaker talks at 60°, walks silently to 115°, talks again; living room by day"
seed: 91
duration: 16.5
room: {size: [6.0, 5.0, 3.0], t60: 0.4}
head: {position: [3.0, 1.5, 1.2], yaw: 0}
microphones: {preset: robot_head}
camera: {image_size: [640, 480], fps: 30, horizontal_fov: 60}
lighting: day
background: {image: home}
people:
  - name: speaker
    target: true
    trajectory:
      - {t: 0.0, position: {azimuth: 60, distance: 1.8}}
      - {t: 5.8, position: {azimuth: 60, distance: 1.8}}
      - {t: 7.3, position: {azimuth: 115, distance: 1.8}}
    appearance: {face: voc_2008_001009_0}
    utterances:
      - {start: 1.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 7.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0002.wav}
      - {start: 11.8, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0003.wav}
noise:
  - {type: diffuse, spectrum: pink, snr_db: 25}
  - {type: sensor, snr_db: 30}
conditions: {split: test, motion: step}
