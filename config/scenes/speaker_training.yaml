# Speaker training (seed 000 §A6): the head stays still while the speaker stands at each of the
# 18 bin centres (5°, 15°, …, 175°) in turn, 1.6 m away, and talks there; the rows of the likelihood
# tables P(A|S) and P(V|S) come from the histograms of each stay. The speaker steps to the next bin
# centre in 0.4 s and is silent then; truth.csv gives the bin at every frame. Training faces and
# background only (never the test split's). Silent for the first 1.5 s.
# `percept simulate config/scenes/speaker_training.yaml --out out/speaker_training`
scene: speaker_training
doc: speaker at each of the 18 bin centres in turn, head still, by day
seed: 71
duration: 90.5
room: {size: [6.0, 5.0, 3.0], t60: 0.4}
head: {position: [3.0, 2.0, 1.2], yaw: 0}
microphones: {preset: robot_head}
camera: {image_size: [640, 480], fps: 30, horizontal_fov: 60}
lighting: day
background: {image: rubberwhale}
people:
  - name: trainer
    target: true
    trajectory:
      - {t: 0.0, position: {azimuth: 5, distance: 1.6}}
      - {t: 5.0, position: {azimuth: 5, distance: 1.6}}
      - {t: 5.4, position: {azimuth: 15, distance: 1.6}}
      - {t: 10.0, position: {azimuth: 15, distance: 1.6}}
      - {t: 10.4, position: {azimuth: 25, distance: 1.6}}
      - {t: 15.0, position: {azimuth: 25, distance: 1.6}}
      - {t: 15.4, position: {azimuth: 35, distance: 1.6}}
      - {t: 20.0, position: {azimuth: 35, distance: 1.6}}
      - {t: 20.4, position: {azimuth: 45, distance: 1.6}}
      - {t: 25.0, position: {azimuth: 45, distance: 1.6}}
      - {t: 25.4, position: {azimuth: 55, distance: 1.6}}
      - {t: 30.0, position: {azimuth: 55, distance: 1.6}}
      - {t: 30.4, position: {azimuth: 65, distance: 1.6}}
      - {t: 35.0, position: {azimuth: 65, distance: 1.6}}
      - {t: 35.4, position: {azimuth: 75, distance: 1.6}}
      - {t: 40.0, position: {azimuth: 75, distance: 1.6}}
      - {t: 40.4, position: {azimuth: 85, distance: 1.6}}
      - {t: 45.0, position: {azimuth: 85, distance: 1.6}}
      - {t: 45.4, position: {azimuth: 95, distance: 1.6}}
      - {t: 50.0, position: {azimuth: 95, distance: 1.6}}
      - {t: 50.4, position: {azimuth: 105, distance: 1.6}}
      - {t: 55.0, position: {azimuth: 105, distance: 1.6}}
      - {t: 55.4, position: {azimuth: 115, distance: 1.6}}
      - {t: 60.0, position: {azimuth: 115, distance: 1.6}}
      - {t: 60.4, position: {azimuth: 125, distance: 1.6}}
      - {t: 65.0, position: {azimuth: 125, distance: 1.6}}
      - {t: 65.4, position: {azimuth: 135, distance: 1.6}}
      - {t: 70.0, position: {azimuth: 135, distance: 1.6}}
      - {t: 70.4, position: {azimuth: 145, distance: 1.6}}
      - {t: 75.0, position: {azimuth: 145, distance: 1.6}}
      - {t: 75.4, position: {azimuth: 155, distance: 1.6}}
      - {t: 80.0, position: {azimuth: 155, distance: 1.6}}
      - {t: 80.4, position: {azimuth: 165, distance: 1.6}}
      - {t: 85.0, position: {azimuth: 165, distance: 1.6}}
      - {t: 85.4, position: {azimuth: 175, distance: 1.6}}
      - {t: 90.0, position: {azimuth: 175, distance: 1.6}}
    appearance: {face: voc_2008_002079_3, skin_tone: 2}
    utterances:
      - {start: 1.5, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 6.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
      - {start: 11.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 16.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
      - {start: 21.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 26.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
      - {start: 31.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 36.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
      - {start: 41.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 46.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
      - {start: 51.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 56.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
      - {start: 61.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 66.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
      - {start: 71.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 76.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
      - {start: 81.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 86.0, duration: 3.2, file: ../../../shared/data/audio/speech/cmu_arctic_us_axb_a0004.wav}
noise:
  - {type: point, name: dishes, file: ../../../shared/data/audio/noise/doing_the_dishes.wav, position: [5.4, 4.5, 1.0], offset: 70.0, snr_db: 23.0103}
  - {type: diffuse, spectrum: pink, snr_db: 25.2288}
  - {type: sensor, snr_db: 26.9897}
conditions: {split: train, phase: training}
