# Trains shape_nn's network (config/ksera/README.md) on one recording folder of a KSERA data set;
# run once per recording of train/ with accumulate=false for the first and true for the rest.
pipeline: train_shape_nn
doc: trains the KSERA fixed-shape cue (shape_nn) on patches at a recording's ground truth
defaults:
  fps: 15
  patch: 80
  accumulate: "false"
  model: config/ksera/shape_nn.yml
  samples: "${out}/shape_nn_samples.yml"
nodes:
  video:
    type: video_source
    params: {source: "${input}/ceiling.avi", timestamps: fps, fps: "${fps}", camera_id: ceiling, live: "no"}
  truth:
    type: mot_source
    params: {path: "${input}/gt.txt", fps: "${fps}"}
  trainer:
    type: shape_nn_trainer
    inputs: {image: video.image, truth: truth.tracks}
    params: {path: "${model}", patch: "${patch}", camera: "${input}/ceiling_camera.yaml", samples: "${samples}", accumulate: "${accumulate}", every: 5, negatives: 6}
