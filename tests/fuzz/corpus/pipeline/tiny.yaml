pipeline: tiny
nodes: {a: {type: tee}}
