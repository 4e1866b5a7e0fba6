pipeline: anchors
defaults: &d {x: 1}
nodes:
  a: &n {type: throttle, inputs: {in: b.out}}
  b: {<<: *n, type: tee, inputs: {in: a.out}}
variants: {v: {nodes: *d}}
