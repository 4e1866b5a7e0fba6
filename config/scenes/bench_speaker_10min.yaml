# The speaker localizer's bench scene (issue 8, bench/run_speaker_bench.sh): ten minutes of a speaker
# who walks between four places in front of the robot head and speaks twice at each stop, a silent
# second person, 640×480 video at 30 fps. Synthesized voices and packaged photos only, so the bench
# needs no data download.
scene: bench_speaker_10min
doc: ten minutes of a speaker moving between four places and talking, for the real-time-factor bench
seed: 21
duration: 600.0
room: {size: [6.0, 5.0, 3.0], t60: 0.4}
head: {position: [3.0, 1.5, 1.2], yaw: 0}
microphones: {preset: robot_head}
camera: {image_size: [640, 480], fps: 30, horizontal_fov: 60}
lighting: day
background: {image: home}
people:
  - name: alice
    target: true
    appearance: {face: astronaut, skin_tone: 1, clothing: [40, 70, 150]}
    trajectory:
      - {t: 0.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 18.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 20.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 38.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 40.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 58.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 60.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 78.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 80.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 98.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 100.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 118.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 120.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 138.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 140.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 158.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 160.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 178.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 180.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 198.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 200.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 218.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 220.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 238.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 240.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 258.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 260.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 278.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 280.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 298.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 300.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 318.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 320.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 338.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 340.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 358.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 360.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 378.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 380.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 398.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 400.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 418.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 420.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 438.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 440.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 458.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 460.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 478.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 480.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 498.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 500.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 518.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 520.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 538.0, position: {azimuth: 100, distance: 1.8}}
      - {t: 540.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 558.0, position: {azimuth: 115, distance: 1.8}}
      - {t: 560.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 578.0, position: {azimuth: 70, distance: 1.8}}
      - {t: 580.0, position: {azimuth: 85, distance: 1.8}}
      - {t: 598.0, position: {azimuth: 85, distance: 1.8}}
    utterances:
      - {start: 2.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 9.0, text: "I am going to walk a little now."}
      - {start: 22.0, text: "I am going to walk a little now."}
      - {start: 29.0, text: "Please turn your head and look at me."}
      - {start: 42.0, text: "Please turn your head and look at me."}
      - {start: 49.0, text: "This is a long test of the speaker localizer."}
      - {start: 62.0, text: "This is a long test of the speaker localizer."}
      - {start: 69.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 82.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 89.0, text: "I am going to walk a little now."}
      - {start: 102.0, text: "I am going to walk a little now."}
      - {start: 109.0, text: "Please turn your head and look at me."}
      - {start: 122.0, text: "Please turn your head and look at me."}
      - {start: 129.0, text: "This is a long test of the speaker localizer."}
      - {start: 142.0, text: "This is a long test of the speaker localizer."}
      - {start: 149.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 162.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 169.0, text: "I am going to walk a little now."}
      - {start: 182.0, text: "I am going to walk a little now."}
      - {start: 189.0, text: "Please turn your head and look at me."}
      - {start: 202.0, text: "Please turn your head and look at me."}
      - {start: 209.0, text: "This is a long test of the speaker localizer."}
      - {start: 222.0, text: "This is a long test of the speaker localizer."}
      - {start: 229.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 242.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 249.0, text: "I am going to walk a little now."}
      - {start: 262.0, text: "I am going to walk a little now."}
      - {start: 269.0, text: "Please turn your head and look at me."}
      - {start: 282.0, text: "Please turn your head and look at me."}
      - {start: 289.0, text: "This is a long test of the speaker localizer."}
      - {start: 302.0, text: "This is a long test of the speaker localizer."}
      - {start: 309.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 322.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 329.0, text: "I am going to walk a little now."}
      - {start: 342.0, text: "I am going to walk a little now."}
      - {start: 349.0, text: "Please turn your head and look at me."}
      - {start: 362.0, text: "Please turn your head and look at me."}
      - {start: 369.0, text: "This is a long test of the speaker localizer."}
      - {start: 382.0, text: "This is a long test of the speaker localizer."}
      - {start: 389.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 402.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 409.0, text: "I am going to walk a little now."}
      - {start: 422.0, text: "I am going to walk a little now."}
      - {start: 429.0, text: "Please turn your head and look at me."}
      - {start: 442.0, text: "Please turn your head and look at me."}
      - {start: 449.0, text: "This is a long test of the speaker localizer."}
      - {start: 462.0, text: "This is a long test of the speaker localizer."}
      - {start: 469.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 482.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 489.0, text: "I am going to walk a little now."}
      - {start: 502.0, text: "I am going to walk a little now."}
      - {start: 509.0, text: "Please turn your head and look at me."}
      - {start: 522.0, text: "Please turn your head and look at me."}
      - {start: 529.0, text: "This is a long test of the speaker localizer."}
      - {start: 542.0, text: "This is a long test of the speaker localizer."}
      - {start: 549.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 562.0, text: "Hello robot, can you hear me from over here?"}
      - {start: 569.0, text: "I am going to walk a little now."}
      - {start: 582.0, text: "I am going to walk a little now."}
      - {start: 589.0, text: "Please turn your head and look at me."}
  - name: bob
    position: {azimuth: 120, distance: 2.6}
    appearance: {face: messi, skin_tone: 3}
noise:
  - {type: diffuse, spectrum: pink, snr_db: 20}
  - {type: sensor, snr_db: 30}
conditions: {lighting: day, background: home}
