# KSERA person and robot localization from the ceiling camera (issue 10; seed 001, algorithms.md B1,
# B2, B7): two particle filters, each a pf_predict/pf_update pair closed through a back-edge, four
# cues scoring the person's particles, Sigma-Pi combining them, CLEAR MOT scoring the person.
#
#   video ─┬─> person_predict ─> person_{color,shape,motion,nn} ─> person_weights (sigma_pi) ─> person_update ─> person_floor ─> tracks.txt
#          │      ^  ^ (back-edges: posterior, moving flag; person_motion holds the track)        ^ exclude      (foot_point)
#          └─> robot_predict ─> robot_look ─> robot_update ───────────────────────────────────────┘─> robot_tracks.txt
#                 ^ (back-edges: posterior, velocity,   ^ exclude: person_update.tracks (back-edge)
#                    robot_look's detections)  (the commanded velocity comes from robot_commands.csv)
#
# person_floor puts the person's floor position at the feet of their foreground silhouette (the
# point nearest the lens's nadir), which holds for any height, and under the lap of a seated person
# (whose feet are half a metre ahead).
#
# The person's filter cannot lock onto the moving robot: the robot's own filter (its known look from
# above and its commanded motion) tracks it, and person_update gives no weight to particles inside the robot's
# box (`exclude`). The robot's filter likewise stays out of the person's box, and each filter gives
# way only to a track at least as confident as its own (`exclude_only_surer`), so a robot filter that
# strays onto the person does not push the person's filter off (variant one_way_exclusion: the
# robot's filter free to sit on the person). shape_nn was also trained with the robot as a negative
# (config/ksera/README.md).
#
#   percept simulate config/scenes/ksera_person_moving.yaml --out rec/ksera_person_moving
#   percept run pipelines/ksera_localization.yaml --set input=rec/ksera_person_moving --out out/ksera
#
# Writes tracks.txt (the person, id 1, MOTChallenge), robot_tracks.txt (id 100), robot_pose.csv (the
# robot filter's x, y, heading per frame) and clear_mot.json (floor-distance gate 0.3 m between the track's floor position, through the
# recording's camera calibration, and gt.txt's; the person only).
pipeline: ksera_localization
doc: person and robot localization from a ceiling camera (particle filters, four cues, Sigma-Pi; seed 001)
defaults:
  input: rec/ksera_person_moving
  fps: 15
  particles: 500
  patch: 40
  box: 40
  model: config/ksera/shape_nn.yml
  nn_patch: 80
  camera: "${input}/ceiling_camera.yaml"
  robot_camera: "${camera}"
  robot_template: config/ksera/robot_top.png
  robot_template_width: 0.5
  match_rule: floor_distance
nodes:
  video:
    type: video_source
    params: {source: "${input}/ceiling.avi", timestamps: fps, fps: "${fps}", camera_id: ceiling, live: "no"}
  commands:
    type: base_velocity_source
    params: {path: "${input}/robot_commands.csv"}

  # The person: (x, y) random walk, wide while the motion cue says the person moves.
  person_predict:
    type: pf_predict
    inputs:
      image: video.image
      posterior: {from: person_update.particles, back_edge: true}
      moving: {from: person_motion.moving, back_edge: true}
    # The random walk has no velocity (eq. 3), so a narrow walk lags behind a walking person (0.5 m/s
    # at 15 fps is ~8 px a frame at 640x480 here). sigma_moving was chosen on val/ over three seed sets
    # (12 px: 64.0% mean MOTA, 18 px: 69.0%); 24 px scored as well but fails the seated scene's test,
    # since a held seated person keeps the `moving` flag up. Measurements: docs/results.md, session 10.
    params: {model: person, particles: "${particles}", seed: 1, sigma_still: 2, sigma_moving: 18}
  person_color:
    type: color_memory
    inputs: {image: video.image, particles: person_predict.particles, estimate: {from: person_update.tracks, back_edge: true}}
    # Slow learning, and only at a sure estimate (chosen on the data set's val/ split): a memory that
    # learns fast at a slightly-off estimate drifts onto the floor or furniture and stays there.
    params: {patch: "${patch}", target_id: 1, learning_rate: 0.01, learn_confidence: 0.9}
  person_shape:
    type: shape_memory
    inputs: {image: video.image, particles: person_predict.particles, estimate: {from: person_update.tracks, back_edge: true}}
    params: {patch: "${patch}", target_id: 1, learn_confidence: 0.9}
  # The background is not learnt under the person's track (`hold`), so a person who sits down stays
  # foreground (val/: motion_only 37.4% -> 44.3% MOTA). A region of 2,500 px (a moved armchair is
  # about 5,000 here) that turns foreground at once is a change of the room, not a mover
  # (`sudden_area`; a light switch's flood, over 10% of the frame, is left alone). Chosen on val/
  # (three draws): motion_only 69.0% -> 70.3% (+1.2 [-2.3, +5.4]), the changed room 75.0% -> 82.4%,
  # the other scenarios within 0.1 point; test/ 65.3% -> 65.5% (docs/results.md).
  person_motion:
    type: motion_cue
    inputs: {image: video.image, particles: person_predict.particles, hold: {from: person_update.tracks, back_edge: true}}
    params: {patch: "${patch}", sudden_area: 2500}
  person_nn:
    type: shape_nn
    inputs: {image: video.image, particles: person_predict.particles}
    # The network was trained on 80-px patches (config/ksera/README.md), about a person's length here.
    params: {patch: "${nn_patch}", model: "${model}", camera: "${camera}"}
  person_weights:
    type: sigma_pi
    inputs: {color: person_color.scores, shape: person_shape.scores, motion: person_motion.scores, nn: person_nn.scores}
    params: {combination: sigma_pi, fixed: [motion]}
  person_update:
    type: pf_update
    inputs: {predicted: person_predict.particles, weights: person_weights.weights, exclude: robot_update.tracks}
    # min_confidence 0.3 (the node's default is 0.5), chosen on val/: a track is emitted when 30% of
    # the weight lies in its box. val/ MOTA at 0.5 / 0.3 / 0.15: motion_only 27.1% / 35.1% / 31.5%;
    # at 0.5 / 0.3: sigma_pi -39.1% / -37.0%, sigma_pi_no_nn 14.8% / 17.5%.
    params: {id: 1, box_size: ["${box}", "${box}"], seed: 2, camera: "${camera}", tracked_height: 1.4, target_height: 1.7,
             min_confidence: 0.3, exclude_only_surer: true}
  # The person's floor position at the feet of their silhouette, whatever their height, or under
  # their lap when they sit (val/: motion_only 44.3% -> 56.3% MOTA against the estimate mapped at
  # 1.4 m; 58.0% -> 64.9% with the seated rule, moving_and_sitting 10.0% -> 50.7%). A walker whose
  # "feet" lie over 1.4 times as far out as their track's own floor position has legs as dark as the
  # floor, and keeps that position (chosen on train/, session 17: train/009 by night 5.3% -> 72.4% MOTA;
  # variant trusted_feet without it).
  person_floor:
    type: foot_point
    inputs: {tracks: person_update.tracks, foreground: person_motion.foreground}
    params: {camera: "${camera}", target_height: 1.7}

  # The robot: (x, y, heading) moved by its commanded velocity, weighed by its known look from above
  # (template_cue: config/ksera/robot_top.png, the light top with its red heading marker, drawn by
  # scripts/robot_template.py from the robot's specification). Once a second the cue searches the
  # whole frame, and pf_predict draws a twentieth of the particles around the poses it found: the
  # correlation peaks within a few pixels of the robot, too narrow for uniform draws to find.
  # Measured on train/ (three draws, docs/results.md session 17): the robot's box within 15 px of the
  # truth in 53% of the frames weighed by the motion cue (variant robot_by_motion: a slow robot fades
  # into MOG2's background, and the filter goes to the walking person), in 96% by its look.
  robot_predict:
    type: pf_predict
    inputs:
      image: video.image
      posterior: {from: robot_update.particles, back_edge: true}
      velocity: {from: commands.velocity, back_edge: true}
      proposals: {from: robot_look.detections, back_edge: true}
    params: {model: robot, particles: "${particles}", seed: 3, camera: "${camera}", plane_height: 0.58}
  robot_look:
    type: template_cue
    inputs: {image: video.image, particles: robot_predict.particles}
    params: {template: "${robot_template}", template_width: "${robot_template_width}", plane_height: 0.58, camera: "${robot_camera}",
             search_every: 15}
  # The robot's filter stays out of the person's last box unless it is surer of its own track.
  # Chosen on val/: motion_only 64.9% -> 67.1% MOTA (the robot's filter had sat on the person in the
  # first seconds of most recordings, and person_update's exclusion then pushed the person's filter
  # off); 68.9% with every box excluded, but then, on the seated scene of
  # tests/tracking/test_ksera_seated.cpp, the robot's filter strayed onto the sitting person and the
  # two filters swapped for good (MOTA 69% -> 23%). Margins of 10 / 20 px: 68.6% / 60.5%, within
  # the runs' noise at 10; test/ was scored with 0.
  robot_update:
    type: pf_update
    inputs: {predicted: robot_predict.particles, weights: robot_look.scores, exclude: {from: person_update.tracks, back_edge: true}}
    params: {id: 100, box_size: ["${box}", "${box}"], seed: 4, camera: "${camera}", tracked_height: 0.58, target_height: 0.58,
             exclusion_margin: 0, exclude_only_surer: true}

  tracks:
    type: mot_sink
    inputs: {tracks: person_floor.tracks}
    params: {path: "${out}/tracks.txt", fps: "${fps}"}
  robot_tracks:
    type: mot_sink
    inputs: {tracks: robot_update.tracks}
    params: {path: "${out}/robot_tracks.txt", fps: "${fps}"}
  robot_pose:
    type: csv_sink
    inputs: {in: robot_update.pose}
    params: {path: "${out}/robot_pose.csv"}
  score:
    type: clear_mot
    inputs: {tracks: person_floor.tracks}
    params:
      ground_truth: "${input}/gt.txt"
      fps: "${fps}"
      rule: "${match_rule}"
      gate_m: 0.3
      target_id: 1
      path: "${out}/clear_mot.json"
variants:
  sigma_pi:
    doc: the seed's Sigma-Pi (eq. 4) with Hebbian reliabilities (eqs. 6-7); the base pipeline, named for --variants lists
    nodes:
      person_weights: {params: {combination: sigma_pi}}
  sigma_pi_no_nn:
    doc: "Sigma-Pi over colour, shape and motion, the shape network left out (with session 10's network, on val/ it took MOTA from -39.1% to +14.8%; session 13's network: docs/results.md)"
    nodes:
      person_weights: {inputs: {color: person_color.scores, shape: person_shape.scores, motion: person_motion.scores, nn: null}}
  sigma_pi_gated:
    doc: "Sigma-Pi with every term that leaves out the motion cue held at reliability 0: the memories, learnt at the estimate, count only where something moves (val/: 62.0%)"
    nodes:
      person_weights:
        params:
          alpha: [0, 0, 1, 0, 0, 1, 0, 1, 0, 1, 1, 0, 1, 1]
          fixed: [motion, color, shape, nn, color*shape, color*nn, shape*nn, color*shape*nn]
  sum:
    doc: the weighted sum of the four activations (no products, no adaptation)
    nodes:
      person_weights: {params: {combination: sum}}
  product:
    doc: the product of the four activations
    nodes:
      person_weights: {params: {combination: product}}
  color_only:
    doc: the colour memory alone weighs the person's particles
    nodes:
      person_update: {inputs: {weights: person_color.scores}}
  shape_only:
    doc: the ORB shape memory alone weighs the person's particles
    nodes:
      person_update: {inputs: {weights: person_shape.scores}}
  motion_only:
    doc: the motion cue alone weighs the person's particles
    nodes:
      person_update: {inputs: {weights: person_motion.scores}}
  nn_only:
    doc: the offline-trained shape network alone weighs the person's particles
    nodes:
      person_update: {inputs: {weights: person_nn.scores}}
  no_sudden_changes:
    doc: "ablation: a change of the room that appears all at once (moved furniture) stays foreground until MOG2 learns it (until session 15)"
    nodes:
      person_motion: {params: {sudden_area: 0}}
  no_hold:
    doc: "ablation: the person's motion cue learns the background everywhere, under the person too"
    nodes:
      person_motion: {inputs: {image: video.image, particles: person_predict.particles, hold: null}}
  centroid_floor:
    doc: "ablation: the person's floor position is pf_update's estimate mapped to the floor at 1.4 m (no foot_point)"
    nodes:
      tracks: {inputs: {tracks: person_update.tracks}}
      score: {inputs: {tracks: person_update.tracks}}
  trusted_feet:
    doc: "ablation: a walker's feet are believed however far out they lie (until session 16)"
    nodes:
      person_floor: {params: {walking_speed: 0}}
  feet_only:
    doc: "ablation: a seated person is placed at their feet too (foot_point's seated rule off)"
    nodes:
      person_floor: {params: {seated_below: 0}}
  one_way_exclusion:
    doc: "ablation: only the person's filter stays out of the robot's box, whatever the confidences (until session 9)"
    nodes:
      robot_update: {inputs: {exclude: null}}
      person_update: {params: {exclude_only_surer: false}}
  robot_by_motion:
    doc: "ablation: the robot's filter weighs the motion cue instead of its known look, without proposals (until session 16)"
    nodes:
      robot_motion: &robot_motion
        type: motion_cue
        inputs: {image: video.image, particles: robot_predict.particles, foreground: person_motion.foreground}
        params: {patch: "${patch}"}
      robot_predict: &no_proposals {inputs: {proposals: null}}
      robot_update: {inputs: {weights: robot_motion.scores}}
  robot_appearance:
    doc: "the robot's filter weighs its known colours, its shape memory and the motion cue (Sigma-Pi), without its look from above (session 8)"
    nodes:
      robot_motion: *robot_motion
      robot_predict: *no_proposals
      robot_color:
        type: color_memory
        inputs: {image: video.image, particles: robot_predict.particles, estimate: {from: robot_update.tracks, back_edge: true}}
        params:
          patch: "${patch}"
          target_id: 100
          reference_bgr: [222, 220, 218, 222, 220, 218, 222, 220, 218, 75, 70, 70, 30, 40, 225]
          rise: 1.0
      robot_shape:
        type: shape_memory
        inputs: {image: video.image, particles: robot_predict.particles, estimate: {from: robot_update.tracks, back_edge: true}}
        params: {patch: "${patch}", target_id: 100}
      robot_weights:
        type: sigma_pi
        inputs: {color: robot_color.scores, shape: robot_shape.scores, motion: robot_motion.scores}
        params: {combination: sigma_pi, fixed: [motion]}
      robot_update: {inputs: {weights: robot_weights.weights}}
  overlay:
    doc: "also write the ceiling view annotated as the seed's Figure 2: both particle clouds (the robot's with headings), both tracks, the ground truth"
    nodes:
      truth:
        type: mot_source
        params: {path: "${input}/gt.txt", fps: "${fps}"}
      overlay:
        type: overlay_writer
        inputs: {image: video.image, truth: truth.tracks, tracks: person_floor.tracks, robot_tracks: robot_update.tracks,
                 particles: person_update.particles, robot_particles: robot_update.particles}
        params: {path: "${out}/overlay.mp4", fps: "${fps}", still_every: 2, camera: "${camera}"}
