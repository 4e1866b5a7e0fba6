# A speaker walks across the front of the robot head from its right (30°) to its left (150°) while
# talking, in a reverberant room (T60 0.6 s) with pink diffuse noise and a babble of four other
# talkers, seen by the head camera by day against the building photo.
scene: speaker_walking
doc: a speaker walking from 30° to 150° at 2 m, diffuse noise and babble
seed: 7
room:
  size: [7.0, 6.0, 3.0]
  t60: 0.6
head: {position: [3.5, 2.0, 1.25], yaw: 0}
microphones: {preset: robot_head}
people:
  - name: bob
    target: true
    trajectory:
      - {t: 0.0, position: {azimuth: 30, distance: 2.0}}
      - {t: 2.0, position: {azimuth: 30, distance: 2.0}}
      - {t: 6.0, position: {azimuth: 90, distance: 2.0}}
      - {t: 10.0, position: {azimuth: 150, distance: 2.0}}
    utterances:
      - {start: 2.0, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
      - {start: 5.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0005.wav}
      - {start: 8.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0006.wav}
noise:
  - {type: diffuse, spectrum: pink, field: spherical, snr_db: 25}
  - type: babble
    talkers: 4
    files:
      - ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav
      - ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0002.wav
      - ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0003.wav
    snr_db: 15
  - {type: sensor, snr_db: 35}
conditions: {motion: walking}
camera: {image_size: [640, 480], fps: 30, intrinsics: {fx: 525, fy: 525, cx: 319.5, cy: 239.5}}
lighting: day
background: {image: building}
