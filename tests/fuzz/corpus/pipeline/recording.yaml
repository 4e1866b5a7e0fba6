pipeline: replay
nodes:
  play:
    type: player
    params: {path: x.prec, streams: [a, b], types: [Flag, ""], rate: 1.5}
  rec:
    type: recorder
    inputs: {in0: play.out0, in7: play.out1}
    params: {path: "${out}/y.prec", names: [a]}
  csv: {type: csv_sink, inputs: {in: play.out2}, params: {path: "${out}/c.csv", stream: s}}
