# The README's demo (issue 8): a speaker at 80° talks, walks to 100° and talks again, while a second
# person stands silent at 115°; the living-room background by day. Everything comes from Debian
# packages (espeak-ng voices, the scikit-image and OpenCV sample photos), so the demo needs no data
# download. `bash scripts/demo.sh` simulates it into out/speaker_demo/recording and runs
# pipelines/speaker_localization.yaml on it.
scene: speaker_demo
doc: a speaker at 80° then 100° talking, a silent second person at 115°, by day
seed: 7
duration: 12.0
room: {size: [6.0, 5.0, 3.0], t60: 0.4}
head: {position: [3.0, 1.5, 1.2], yaw: 0}
microphones: {preset: robot_head}
camera: {image_size: [640, 480], fps: 30, horizontal_fov: 60}
lighting: day
background: {image: home}
people:
  - name: alice
    target: true
    trajectory:
      - {t: 0.0, position: {azimuth: 80, distance: 1.6}}
      - {t: 5.5, position: {azimuth: 80, distance: 1.6}}
      - {t: 6.5, position: {azimuth: 100, distance: 1.6}}
    appearance: {face: astronaut, skin_tone: 1, clothing: [40, 70, 150]}
    utterances:
      - {start: 1.2, text: "Hello robot, I am standing over here, to your right.", voice: en-us, speed: 150}
      - {start: 7.0, text: "Now I have moved a little to your left. Can you find me?", voice: en-us, speed: 150}
  - name: bob
    position: {azimuth: 115, distance: 2.4}
    appearance: {face: messi, skin_tone: 3}
noise:
  - {type: diffuse, spectrum: pink, snr_db: 25}
  - {type: sensor, snr_db: 30}
conditions: {lighting: day, background: home}
