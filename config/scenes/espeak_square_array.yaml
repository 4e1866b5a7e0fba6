# Two synthesized talkers (espeak-ng, Debian package espeak-ng) around a 4-microphone square array
# with 0.135 m sides: the target in front at 100°, a second talker behind at 250° speaking at the
# same time. Anechoic room (t60: 0) and white sensor noise only.
scene: espeak_square_array
seed: 3
room: {size: [5.0, 5.0, 2.8], t60: 0}
head: {position: [2.5, 2.5, 1.3], yaw: 30}
microphones: {preset: square_4, spacing: 0.135}
people:
  - name: target
    target: true
    position: {azimuth: 100, distance: 1.5}
    espeak: {voice: en-us, speed: 150, pitch: 45}
    utterances:
      - {start: 1.2, text: "Hello robot. Can you hear me from over here?"}
      - {start: 4.5, text: "Now turn your head towards my voice, please.", voice: en-gb}
  - name: interferer
    position: {azimuth: 250, distance: 2.0, height: 0.3}
    level_db: -34
    utterances:
      - {start: 0.5, text: "The kettle is boiling in the kitchen.", voice: en-us+f3, speed: 170}
noise:
  - {type: sensor, level_db: -70}
