# Speaker test, ambient noise at 0 dB SNR (conventions.md: speech over noise power at the microphones).
# Difficulty is fixed here before anything is tuned on it (issue 6); conditions.json records it.
# `percept simulate config/scenes/speaker_snr_00.yaml --out out/speaker_snr_00`
scene: speaker_snr_00
doc: "speaker at 85° by day, 0 dB SNR (dishes 50%, diffuse 30%, sensor 20% of the noise power)"
seed: 50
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
    position: {azimuth: 85, distance: 1.7}
    appearance: {face: astronaut}
    utterances:
      - {start: 1.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0003.wav}
      - {start: 5.0, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0006.wav}
noise:
  - {type: point, name: dishes, file: ../../../shared/data/audio/noise/doing_the_dishes.wav, position: [5.4, 4.5, 1.0], offset: 70.0, snr_db: 3.0103}
  - {type: diffuse, spectrum: pink, snr_db: 5.2288}
  - {type: sensor, snr_db: 6.9897}
conditions: {split: test, snr_db: 0}
