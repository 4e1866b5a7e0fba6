# Speaker following (issue 9): the speaker stands at 110° and talks with short pauses while a silent
# person walks across the room between the robot and the back wall, from its right (40°) to its left
# (150°) at 2.6 m. The walker is seen (and moves) but says nothing: the head must stay on the speaker.
# Fixed before anything was tuned on it; a change of difficulty is its own commit with its reason.
# `percept simulate config/scenes/following_walker.yaml --out rec/following_walker`
scene: following_walker
doc: "speaker at 110° talking while a silent person walks past from 40° to 150°; living room by day"
seed: 92
duration: 17.5
room: {size: [6.0, 5.0, 3.0], t60: 0.4}
head: {position: [3.0, 1.5, 1.2], yaw: 0}
microphones: {preset: robot_head}
camera: {image_size: [640, 480], fps: 30, horizontal_fov: 60}
lighting: day
background: {image: home}
people:
  - name: speaker
    target: true
    position: {azimuth: 110, distance: 1.8}
    appearance: {face: voc_2008_001009_0}
    utterances:
      - {start: 1.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 5.6, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0002.wav}
      - {start: 9.9, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0003.wav}
      - {start: 13.7, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
  - name: walker
    trajectory:
      - {t: 0.0, position: {azimuth: 40, distance: 2.6}}
      - {t: 6.0, position: {azimuth: 40, distance: 2.6}}
      - {t: 13.0, position: {azimuth: 150, distance: 2.6}}
noise:
  - {type: diffuse, spectrum: pink, snr_db: 25}
  - {type: sensor, snr_db: 30}
conditions: {split: test, motion: distracter, distracter: silent_walker}
