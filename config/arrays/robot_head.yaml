# The robot head's microphone pair (conventions.md, algorithms.md §A1): 0.135 m apart on the x axis.
# Head frame seen from above: x to the robot's right, y straight ahead, z up; metres. Channel c of
# the audio is microphone c of this list: channel 0 is the left microphone.
name: robot_head
microphones:
  - {name: left, position: [-0.0675, 0.0, 0.0]}
  - {name: right, position: [0.0675, 0.0, 0.0]}
