# The smallest whole pipeline (the runtime's tests and `percept run` examples use it): a two-channel
# tone with a 0.2 ms inter-channel delay, thinned to one frame per 0.25 s, written as CSV and JSON lines.
pipeline: tone_demo
doc: a synthetic two-channel tone, thinned out and written as CSV and JSON lines
defaults:
  duration: 3.0
  period: 0.25
nodes:
  tone:
    type: synthetic_source
    params:
      signal: sine
      frequency: 500
      duration: ${duration}
      channel_delays: [0.0, 0.0002]
  thin:
    type: throttle
    inputs:
      in: tone.frames
    params:
      period: ${period}
  frames:
    type: tee
    inputs:
      in: thin.out
  csv:
    type: csv_sink
    inputs:
      in: frames.out
    params:
      path: ${out}/frames.csv
  jsonl:
    type: jsonl_sink
    inputs:
      in: frames.out
    params:
      path: ${out}/frames.jsonl
variants:
  noise:
    doc: white noise instead of the tone
    nodes:
      tone: {params: {signal: noise}}
  every_frame:
    doc: no thinning; the tee reads the source directly
    nodes:
      frames: {inputs: {in: tone.frames}}
      thin: null
  no_json:
    doc: CSV only
    nodes:
      jsonl: null
