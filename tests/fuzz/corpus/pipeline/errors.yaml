pipeline: broken
plugin_path: [does/not/exist]
nodes:
  tone:
    type: synthetic_sourc
    params: {signal: sin, frequency: -5, channel_delays: [0.1, x]}
  tone:
    type: throttle
  thin:
    type: throttle
    inputs: {in: tone.frame, extra: nowhere.out}
    params: {period: "${undefined}", period: 2}
  cyc1: {type: tee, inputs: {in: cyc2.out}}
  cyc2: {type: tee, inputs: {in: cyc1.out}}
variants:
  v: {nodes: {ghost: {params: {a: 1}}}}
  w: {doc: [not, text], nodes: {thin: null}}
