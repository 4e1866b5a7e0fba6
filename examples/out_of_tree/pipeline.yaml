# Runs the out-of-tree `loudness` node on a synthetic tone and records its levels with the audio.
pipeline: loudness_demo
nodes:
  tone:
    type: synthetic_source
    params: {duration: 0.5, frame: 800, amplitude: 0.1}
  meter:
    type: loudness
    inputs: {audio: tone.frames}
  csv:
    type: csv_sink
    inputs: {in: meter.level}
    params: {path: "${out}/levels.csv"}
  record:
    type: recorder
    inputs: {in0: tone.frames, in1: meter.level}
    params: {path: "${out}/levels.prec", names: [audio, level]}
