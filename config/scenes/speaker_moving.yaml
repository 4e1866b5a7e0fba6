# Speaker test, moving speaker (seed 000 §5): walks across the view from the right to the left while talking.
# Difficulty is fixed here before anything is tuned on it (issue 6); conditions.json records it.
# `percept simulate config/scenes/speaker_moving.yaml --out out/speaker_moving`
scene: speaker_moving
doc: "speaker walking from 60° to 120° at 1.8 m by day while talking"
seed: 61
duration: 8.0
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
      - {t: 1.5, position: {azimuth: 60, distance: 1.8}}
      - {t: 8.0, position: {azimuth: 120, distance: 1.8}}
    appearance: {face: voc_2008_001009_0}
    utterances:
      - {start: 1.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0003.wav}
      - {start: 5.0, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0006.wav}
noise:
  - {type: point, name: dishes, file: ../../../shared/data/audio/noise/doing_the_dishes.wav, position: [5.4, 4.5, 1.0], offset: 70.0, snr_db: 23.0103}
  - {type: diffuse, spectrum: pink, snr_db: 25.2288}
  - {type: sensor, snr_db: 26.9897}
conditions: {split: test, motion: walking}
