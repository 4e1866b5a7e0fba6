# The seed's speaker localizer end to end (algorithms.md §A1–A5; seed 000): on one recording folder
# (conventions.md: `${input}/audio.wav`, `${input}/video.avi`, `${input}/head_camera.yaml`,
# `${input}/microphones.yaml`; for a folder without the last, `--set microphones=config/arrays/robot_head.yaml`),
#   wav_source → gcc_phat, energy_gate → doa_histogram ─┐ p(A)
#   video_source → proto_objects → visual_histogram ────┤ p(V)   → fusion rule → estimates.csv
#   (the gate's voice flags) ───────────────────────────┘
# Writes `estimates.csv` (t, azimuth_head_deg, azimuth_body_deg, confidence, evidence, bin, head_pan_deg,
# posterior_0 … posterior_17; one row per second, stamped at its end) and the histograms of each stream
# (`histograms.csv` audio, `histograms_visual.csv`, `histograms_fused.csv`; t, stream, bin_0 … bin_17,
# observed_mask, has_evidence).
#
#   percept run pipelines/speaker_localization.yaml --set input=DIR --out out/x
#   percept run pipelines/speaker_localization.yaml --set input=DIR --variant product_av
#   percept train pipelines/speaker_localization.yaml --dataset DATA --tables config/fusion/likelihood_tables.yaml
#   percept compare pipelines/speaker_localization.yaml --dataset DATA \
#       --variants weighted_sum,bayes_filter,bayes_av,product_av,product,max,audio_only,vision_only,face_baseline,block,audio_count
#   percept compare pipelines/speaker_localization.yaml --dataset DATA --seconds in_view --variants vision_only,vision_every_object,face_baseline
#   percept compare pipelines/speaker_localization.yaml --dataset DATA --variants weighted_sum,with_faces,face_baseline,audio_only,vision_only
#   percept compare pipelines/speaker_localization.yaml --dataset DATA --variants weighted_sum,weighted_sum+energy_front_end
#   percept compare pipelines/speaker_localization.yaml --dataset DATA \
#       --variants weighted_sum,with_faces,with_faces+faces_at_10hz,with_faces+attended_faces
#
# `with_faces` (beyond the seed) mixes the face detector's histogram into the proto-objects' (histogram_mix,
# objects_weight 0.5, chosen on val/): the most accurate variant on test/ (docs/results.md), but the
# face detector is far below real time on one core (0.2×; 0.55× with `+faces_at_10hz`, as accurate on
# test/), so it is not the default. `with_faces+attended_faces` scans only around the two most salient
# proto-objects: 1.6× real time on one core against 1.0× (bench/README.md), but 4 points below on test/.
#
# The base (default) rule is `weighted_sum`, chosen on val/ for the best accuracy within ±10° over all
# conditions (docs/results.md), the audio weighing 0.8 (chosen on train/ and val/; `even_weights` is ½
# each), with the audio of a voiced second held over the silent second after it
# (`audio_hold`, chosen on val/ too; `no_hold` is the rule without) and GCC-PHAT taking the outer of two
# strong peaks (`outer_peak_ratio`, chosen on val/; `highest_peak` is the seed's maximum) and weighing each
# frequency bin by its onset share (`onset_t60`, chosen on train/; `no_onset` is without); the seed's own
# rule is the `bayes_av` variant. The trained rules read
# `${tables}`, shipped in config/fusion/ (regenerate: the `percept train` line above; it uses the
# `train` variant). Without --set input=DIR the pipeline runs on the README's demo recording, which
# `bash scripts/demo.sh` simulates.
pipeline: speaker_localization
doc: audio-visual speaker localization on a robot head (GCC-PHAT, proto-objects, Bayesian fusion of angle histograms)
defaults:
  input: out/speaker_demo/recording
  tables: config/fusion/likelihood_tables.yaml
  channels: 2
  window: 1024
  hop: 512
  weighting: phat
  interpolation: 16
  # The recording's microphone pair (conventions.md): its distance, and which of them is channel 0.
  microphones: ${input}/microphones.yaml
  # The noise-aware front end (session 16's default; docs/results.md): GCC-PHAT weighs each bin by its
  # speech presence against the noise of the silent first second, and the gate opens 3 dB over the floor.
  margin_db: 3
  noise_calibration: 1.0
  # The direct path is the outer of two strong correlation peaks (session 19; docs/results.md): the
  # room's reflections from nearer broadside stack into a peak that can outgrow the talker's.
  outer_peak_ratio: 0.7
  # Each bin counts with the share of its power above the dying tail of the earlier windows' (session
  # 20; docs/results.md): PHAT gives a reverberant bin the same say as a direct one, whatever its power.
  onset_t60: 0.64
  period: 1.0
  objects_weight: 0.5
  # A second without voice keeps the audio of the second before it (session 19; docs/results.md): the
  # talker is still where they were last heard, and the silent second no longer rests on vision alone.
  audio_hold: 1
  # The audio histogram weighs 0.8 in the sum, the visual 0.2 (session 20, chosen on train/ and val/ with
  # the onset weighting; docs/results.md): the onset-weighted audio is the more reliable cue.
  audio_weight: 0.8
nodes:
  mic:
    type: wav_source
    params: {path: "${input}/audio.wav", window: "${window}", hop: "${hop}", expect_channels: "${channels}"}
  doa:
    type: gcc_phat
    inputs: {frames: mic.frames}
    params: {weighting: "${weighting}", interpolation: "${interpolation}", geometry: "${microphones}",
             noise_calibration: "${noise_calibration}", outer_peak_ratio: "${outer_peak_ratio}", onset_t60: "${onset_t60}"}
  gate:
    type: energy_gate
    inputs: {frames: mic.frames}
    params: {calibration: 1.0, margin_db: "${margin_db}"}
  audio_hist:
    # Each gated window votes with its GCC peak's height × sharpness, not once (the seed's §A3 count is
    # the `audio_count` variant): windows dominated by diffuse noise or reverberation, whose peak is
    # low and broad, count less (docs/results.md: +3.5 points on val/).
    type: doa_histogram
    inputs: {direction: doa.direction, voice: gate.voice}
    params: {period: "${period}", bins: 18, weighting: confidence}
  video:
    type: video_source
    params: {source: "${input}/video.avi", live: "no"}
  objects:
    type: proto_objects
    inputs: {image: video.image}
  visual_hist:
    type: visual_histogram
    inputs: {objects: objects.objects}
    params: {camera: "${input}/head_camera.yaml", period: "${period}", bins: 18}
  fusion:
    type: weighted_sum
    inputs: {audio: audio_hist.histogram, vision: visual_hist.histogram, voice: gate.voice}
    params: {audio_hold: "${audio_hold}", audio_weight: "${audio_weight}"}
  split:
    type: split_estimate
    inputs: {estimate: fusion.estimate}
  estimates:
    type: csv_sink
    inputs: {in: fusion.estimate}
    params: {path: "${out}/estimates.csv"}
  histograms:
    type: csv_sink
    inputs: {in: audio_hist.histogram}
    params: {path: "${out}/histograms.csv", stream: audio}
  visual_histograms:
    type: csv_sink
    inputs: {in: visual_hist.histogram}
    params: {path: "${out}/histograms_visual.csv", stream: vision}
  fused_histograms:
    type: csv_sink
    inputs: {in: split.posterior}
    params: {path: "${out}/histograms_fused.csv", stream: fused}
variants:
  bayes_av:
    doc: the seed's rule ½·(P(S|A)·p(A) + P(S|V)·p(V)), one second at a time
    nodes:
      fusion: {type: bayes_av, params: {tables: "${tables}"}}
  product_av:
    doc: conditional-independence product of the trained posteriors
    nodes:
      fusion: {type: product_av, params: {tables: "${tables}"}}
  bayes_filter:
    doc: the trained posteriors through a discrete Bayes filter over time
    nodes:
      fusion: {type: bayes_filter, params: {tables: "${tables}"}}
  product:
    doc: untrained bin-wise product of the histograms
    nodes:
      fusion: {type: product}
  weighted_sum:
    doc: untrained weighted sum of the histograms, audio weighing `audio_weight` (0.8) (the base pipeline; named for --variants lists)
    nodes:
      fusion: {type: weighted_sum, params: {audio_hold: "${audio_hold}", audio_weight: "${audio_weight}"}}
  highest_peak:
    doc: "gcc_phat takes the highest correlation peak (the seed's), not the outer strong one (val/: 85.9% -> 84.6%)"
    nodes:
      doa: {params: {outer_peak_ratio: 0}}
  even_weights:
    doc: "the audio and visual histograms weigh ½ each (the default until session 20)"
    nodes:
      fusion: {params: {audio_weight: 0.5}}
  no_onset:
    doc: "gcc_phat weighs every bin alike, without the onset weighting (the default until session 20)"
    nodes:
      doa: {params: {onset_t60: 0}}
  no_hold:
    doc: "the default until session 19: a second without voice rests on vision alone (val/: 84.6% -> 82.8%)"
    nodes:
      fusion: {params: {audio_hold: 0}}
  max:
    doc: untrained bin-wise maximum of the histograms
    nodes:
      fusion: {type: max}
  audio_only:
    doc: the audio histogram alone
    nodes:
      fusion: {type: audio_only}
  vision_only:
    doc: the proto-object histogram alone
    nodes:
      fusion: {type: vision_only}
  vision_every_object:
    doc: "the proto-object histogram alone, every region above the threshold voting (max_objects: 0, the seed read literally)"
    nodes:
      objects: {params: {max_objects: 0}}
      fusion: {type: vision_only}
  face_baseline:
    doc: the seed's baseline, OpenCV's face detector alone (its detections' histogram)
    nodes:
      faces: &faces
        type: face_detector
        inputs: {image: video.image}
      face_hist: &face_hist
        type: detections_to_histogram
        inputs: {detections: faces.faces}
        params: {camera: "${input}/head_camera.yaml", period: "${period}", bins: 18}
      fusion: {type: vision_only, inputs: {vision: face_hist.histogram}}
      face_boxes:
        type: csv_sink
        inputs: {in: faces.faces}
        params: {path: "${out}/detections.csv"}
  with_faces:
    doc: "both visual cues: the proto-object and the face-detector histograms mixed (objects_weight) on the fusion rule's vision port"
    nodes:
      faces: *faces
      face_hist: *face_hist
      vision_mix:
        type: histogram_mix
        inputs: {a: visual_hist.histogram, b: face_hist.histogram}
        params: {weight_a: "${objects_weight}"}
      fusion: {inputs: {vision: vision_mix.histogram}}
  faces_at_10hz:
    doc: "the face detector on 10 frames a second (throttle), the seed's camera rate and a third of the cost at 30 fps; with face_baseline or with_faces"
    nodes:
      face_frames: &face_frames {type: throttle, inputs: {in: video.image}, params: {period: 0.1}}
      faces: {type: face_detector, inputs: {image: face_frames.out}}
  attended_faces:
    doc: "the face detector on 10 frames a second, searching only around the two most salient proto-objects (attention-gated); with face_baseline or with_faces (with_faces on test/: 85.3% at 1.6x real time, against 89.6% at 1.0x with faces_at_10hz)"
    nodes:
      face_frames: *face_frames
      candidates: {type: proto_objects, inputs: {image: video.image}, params: {max_objects: 2}}
      faces: {type: face_detector, inputs: {image: face_frames.out, regions: candidates.objects}}
  energy_front_end:
    doc: "the front end until session 16, §A2 as written: plain GCC-PHAT, and the energy gate 10 dB above the noise floor (val/: 82.8% -> 82.4%, 0 dB 65.0% -> 55.0%)"
    nodes:
      doa: {params: {noise_calibration: 0, outer_peak_ratio: 0, onset_t60: 0}}
      gate: {params: {margin_db: 10}}
  audio_count:
    doc: the audio histogram as the seed's §A3 counts it, every gated window once (the base weighs each by its GCC confidence)
    nodes:
      audio_hist: {params: {weighting: count}}
  block:
    doc: "accumulated-GCC audio front end: cross-spectra summed over each gated second, the GCC as p(A)"
    nodes:
      doa:
        type: gcc_block
        inputs: {voice: gate.voice}
        params: {weighting: "${weighting}", interpolation: "${interpolation}", geometry: "${microphones}", period: "${period}",
                 histogram: likelihood}
      audio_hist: null
      fusion: {inputs: {audio: doa.histogram}}
      histograms: {inputs: {in: doa.histogram}}
  overlay:
    doc: also write the annotated video (estimate as a red circle, histogram strips)
    nodes:
      overlay:
        type: overlay_writer
        inputs: {image: video.image, audio: audio_hist.histogram, visual: visual_hist.histogram, fused: split.posterior,
                 estimate: split.direction}
        params: {path: "${out}/overlay.mp4", camera: "${input}/head_camera.yaml"}
  train:
    doc: "the training phase (§A6): the likelihood trainer in place of the fusion rule (percept train)"
    nodes:
      truth:
        type: truth_source
        params: {path: "${input}"}
      fusion: null
      split: null
      estimates: null
      fused_histograms: null
      trainer:
        type: likelihood_trainer
        inputs: {audio: audio_hist.histogram, vision: visual_hist.histogram, truth: truth.rows}
        params: {path: "${out}/likelihood_tables.yaml", period: "${period}"}
