# Speaker test, day (seed 000 §5): a speaker 1.6 m in front of the static robot head at 75° talks
# twice; sunlight through a window on the left saturates part of the view; the living-room
# background; a second person stands silent at 115°. Test-split faces and background.
# `percept simulate config/scenes/speaker_test_day.yaml --out out/speaker_test_day`
scene: speaker_test_day
doc: speaker at 75° by day (window saturating the left of the view), a silent second person
seed: 11
duration: 9.0
room: {size: [6.0, 5.0, 3.0], t60: 0.4}
head: {position: [3.0, 1.5, 1.2], yaw: 0}
microphones: {preset: robot_head}
camera: {image_size: [640, 480], fps: 30, horizontal_fov: 60}
lighting: day
background: {image: home}
clutter: {count: 4}
people:
  - name: alice
    target: true
    position: {azimuth: 75, distance: 1.6}
    appearance: {face: astronaut, skin_tone: 1, clothing: [40, 70, 150]}
    utterances:
      - {start: 1.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0003.wav}
      - {start: 5.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0006.wav}
  - name: bob
    position: {azimuth: 105, distance: 2.4, height: 0.1}
    appearance: {face: voc_2008_001009_0, skin_tone: 3}
noise:
  - {type: diffuse, spectrum: pink, snr_db: 23}
  - {type: sensor, snr_db: 30}
conditions: {lighting: day, background: home, split: test}
