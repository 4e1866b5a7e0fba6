# One speaker standing 1.8 m from the robot head at 60° (to its front right), two utterances, the
# household noise recording from the kitchen corner and sensor noise, in a 6 × 5 × 3 m room with a
# T60 of 0.4 s. `percept simulate config/scenes/speaker_static.yaml --out out/speaker_static`
scene: speaker_static
doc: a speaker at 60° in a living room, dishes at 15 dB SNR, sensor noise at 30 dB
seed: 1
duration: 9.5
room:
  size: [6.0, 5.0, 3.0]
  t60: 0.4
  t60_formula: image_lattice      # sabine | eyring | image_lattice (what the RIRs measure)
head:
  position: [3.0, 2.0, 1.2]       # room frame, metres
  yaw: 0                          # the head looks along the room's +y axis
microphones:
  preset: robot_head              # 2 microphones 0.135 m apart on the head's x axis
people:
  - name: alice
    target: true
    position: {azimuth: 60, distance: 1.8}   # head frame; the mouth at the microphones' height
    level_db: -30
    utterances:
      - {start: 1.5, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0001.wav}
      - {start: 5.6, file: ../../../shared/data/audio/speech/cmu_arctic_us_aew_a0002.wav}
noise:
  - {type: point, name: dishes, file: ../../../shared/data/audio/noise/doing_the_dishes.wav, position: [5.4, 4.5, 1.0], offset: 12.0, snr_db: 15}
  - {type: sensor, snr_db: 30}
conditions: {lighting: day}
