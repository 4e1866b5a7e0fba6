# Fixture of tests/unit/test_variants.cpp: one variant per kind of patch.
pipeline: variants_demo
doc: two number sources paired, for the variant tests
defaults:
  period: 0.5
  factor: 2
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2, 0.3], values: [1, 2, 3]}
  other:
    type: number_source
    params: {times: [0.15]}
  scale:
    type: jitter
    inputs: {in: src.out}
    params: {factor: "${factor}", max_pause_us: 0}
  both:
    type: pair
    inputs: {a: scale.out, b: other.out}
  sink:
    type: csv_sink
    inputs: {in: both.out}
    params: {path: "${out}/pairs.csv"}
variants:
  triple:
    doc: scale by three
    nodes:
      scale: {params: {factor: 3}}
  quadruple:
    doc: scale by four, with pauses
    nodes:
      scale: {params: {factor: 4, max_pause_us: 10}}
  throttled:
    doc: a throttle instead of the scaler
    nodes:
      scale: {type: throttle, params: {period: "${period}"}}
  swapped:
    doc: the pair reads the other source first
    nodes:
      both: {inputs: {a: other.out, b: src.out}}
  alone:
    doc: the pair without its optional input
    nodes:
      both: {inputs: {b: null}}
  extra:
    doc: a second sink
    nodes:
      json: {type: jsonl_sink, inputs: {in: both.out}, params: {path: "${out}/pairs.jsonl"}}
  no_other:
    doc: drop the second source
    nodes:
      other: null
      both: {inputs: {b: null}}
  orphan:
    doc: drop the second source but keep reading it
    nodes:
      other: null
