# Closed-loop speaker following in simulation (issue 9; the seed's experiment 2, algorithms.md §A7):
# the head turns toward the fused speaker azimuth while the localizer keeps working on the moving head.
#
#   sim_head ──pan──┬──(back-edge)──> sim_microphones → gcc_phat, energy_gate → doa_histogram ─┐
#      ^            ├──(back-edge)──> sim_head_camera → proto_objects → visual_histogram ──────┤→ fusion → head_controller
#      │            ├───────────────────────────────────────────────────────────────────────> fusion.pan, head_controller.pan
#      └──────(back-edge)── head_controller.command <─────────────────────────────────────────────────┘
#
# Fusion stays in the head frame (the likelihood tables were trained with the head still); the pan
# it receives gives every estimate its body-frame azimuth too. `input` is the recording folder that
# `percept simulate` wrote for the same scene: its truth.csv (body frame) and head_camera.yaml.
#
#   percept simulate config/scenes/following_step.yaml --out rec/following_step
#   percept run pipelines/speaker_following.yaml --set scene=config/scenes/following_step.yaml \
#       --set input=rec/following_step --set duration=16.5 --out out/following_step
#
# Writes `estimates.csv` (conventions.md), `pan.csv` (the measured pan, 100 Hz), `commands.csv` (the
# controller's setpoints), `decisions.csv` (steer/hold per period, with the reason) and
# `pointing.csv` (per truth row: pan, pointing direction, the speaker's body azimuth, the error).
# `startup` must be `period` + the controller's `latency` (sim_head's doc says why).
#
# The front end stays the seed's plain GCC-PHAT with one vote per gated window, not the localizer's
# (speaker_localization.yaml). Measured in closed loop on following_still (session 21; limit 5°):
# pan peak-to-peak 4.0° as here, 7.1° with the noise calibration and the 3-dB gate, 7.0° with the
# onset weighting, 7.9° with the outer peak, and with confidence-weighted votes the product rule
# sent the head to 145° after 8 s (58° peak-to-peak).
pipeline: speaker_following
doc: the robot head turns toward the speaker (closed loop in simulation; GCC-PHAT, proto-objects, fusion, head control)
defaults:
  scene: config/scenes/following_step.yaml
  input: rec/following_step
  duration: 16.5
  tables: config/fusion/likelihood_tables.yaml
  period: 1.0
  latency: 0.1
  startup: 1.1
  margin_db: 10
nodes:
  head:
    type: sim_head
    inputs: {command: {from: control.command, back_edge: true}}
    params: {duration: "${duration}", startup: "${startup}"}
  mic:
    type: sim_microphones
    inputs: {head_pan: {from: head.pan, back_edge: true}}
    params: {scene: "${scene}"}
  doa:
    type: gcc_phat
    inputs: {frames: mic.frames}
    params: {weighting: phat, interpolation: 16, mic_distance: 0.135}
  gate:
    type: energy_gate
    inputs: {frames: mic.frames}
    params: {calibration: 1.0, margin_db: "${margin_db}"}
  audio_hist:
    type: doa_histogram
    inputs: {direction: doa.direction, voice: gate.voice}
    params: {period: "${period}", bins: 18}
  cam:
    type: sim_head_camera
    inputs: {head_pan: {from: head.pan, back_edge: true}}
    params: {scene: "${scene}"}
  objects:
    type: proto_objects
    inputs: {image: cam.image}
    # Every proto-object above the threshold votes here (the seed's reading). With only each frame's
    # strongest one (the node's default), the winner changes as the head pans and the product rule
    # steps between neighbouring bins: 7.9° of pan peak-to-peak on following_still, against 5° allowed.
    params: {max_objects: 0}
  visual_hist:
    type: visual_histogram
    inputs: {objects: objects.objects}
    params: {camera: "${input}/head_camera.yaml", period: "${period}", bins: 18}
  fusion:
    type: product
    inputs: {audio: audio_hist.histogram, vision: visual_hist.histogram, voice: gate.voice, pan: head.pan}
  control:
    type: head_controller
    inputs: {estimate: fusion.estimate, pan: head.pan}
    params: {period: "${period}", latency: "${latency}"}
  truth:
    type: truth_source
    params: {path: "${input}"}
  pointing:
    type: pointing_error
    inputs: {truth: truth.rows, pan: head.pan}
    sync: {policy: latest, primary: truth}
  estimates:
    type: csv_sink
    inputs: {in: fusion.estimate}
    params: {path: "${out}/estimates.csv"}
  pan_log:
    type: csv_sink
    inputs: {in: head.pan}
    params: {path: "${out}/pan.csv"}
  command_log:
    type: csv_sink
    inputs: {in: control.command}
    params: {path: "${out}/commands.csv"}
  decision_log:
    type: csv_sink
    inputs: {in: control.decision}
    params: {path: "${out}/decisions.csv"}
  pointing_log:
    type: csv_sink
    inputs: {in: pointing.sample}
    params: {path: "${out}/pointing.csv"}
variants:
  bayes_av:
    doc: the seed's trained rule (reads `${tables}`) in place of the untrained product
    nodes:
      fusion: {type: bayes_av, params: {tables: "${tables}"}}
  weighted_sum:
    doc: untrained average of the histograms
    nodes:
      fusion: {type: weighted_sum}
  overlay:
    doc: also write the annotated head-camera video (estimate, histograms) of the run to overlay.mp4
    nodes:
      split:
        type: split_estimate
        inputs: {estimate: fusion.estimate}
      overlay:
        type: overlay_writer
        inputs: {image: cam.image, audio: audio_hist.histogram, visual: visual_hist.histogram, fused: split.posterior,
                 estimate: split.direction}
        params: {path: "${out}/overlay.mp4", camera: "${input}/head_camera.yaml"}
