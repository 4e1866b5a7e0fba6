# Replays the levels recorded by pipeline.yaml: the CSV it writes matches the original run's.
pipeline: loudness_replay
defaults:
  recording: out/loudness_demo/levels.prec
nodes:
  play:
    type: player
    params: {path: "${recording}", streams: [level], types: [Loudness]}
  csv:
    type: csv_sink
    inputs: {in: play.out0}
    params: {path: "${out}/levels.csv"}
