pipeline: loops
defaults: {tol: 0.05}
nodes:
  left: {type: number_source, params: {times: [0.1, 0.2, 0.4], values: [1, 2, 3]}}
  right: {type: number_source, params: {times: [0.12, 0.41]}}
  nearest: {type: pair, inputs: {a: left.out, b: right.out}, sync: {policy: nearest, tolerance: "${tol}"}}
  latest: {type: pair, inputs: {a: left.out, b: right.out}, sync: {policy: latest, primary: b}}
  loop: {type: jitter, inputs: {in: acc.sum}, params: {factor: 0.5, max_pause_us: 0}}
  acc: {type: accumulate, inputs: {x: left.out, previous: {from: loop.out, back_edge: true}}}
  sink: {type: jsonl_sink, inputs: {in: nearest.out}, params: {path: "${out}/x.jsonl"}}
variants:
  exact:
    doc: exact sync
    nodes:
      nearest: {sync: exact}
      latest: null
  rewired:
    nodes:
      sink: {inputs: {in: latest.out}}
