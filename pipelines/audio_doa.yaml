# The acoustic branch of the speaker localizer (algorithms.md §A1–A3) on one recording folder
# (conventions.md: `${input}/audio.wav`, channel 0 the left microphone, opening with ≥ 1 s of silence):
#   wav_source → gcc_phat → energy_gate → doa_histogram
# Writes `estimates.csv` (one row per window: t, azimuth_head_deg, ...) and `histograms.csv`
# (t, stream=audio, bin_0 … bin_17, observed_mask, has_evidence; one row per second, stamped at its end)
# and `voice.csv` (the gate's flag per window).
#
#   percept run pipelines/audio_doa.yaml                                  # the bundled demo recording
#   percept run pipelines/audio_doa.yaml --set input=DIR --out out/x      # any recording folder
#   percept run pipelines/audio_doa.yaml --variant block+scot             # variants compose
#
# Interpolation factor 16 by default: at factor 1 the parabola through a PHAT peak is biased by up to
# ~0.1 sample (0.6 reads as 0.706 on the peer vectors), about 1° at broadside and more towards the axis;
# zero-padding by 16 brings bin-centre errors within 0.5° over 35°–145° (tests/audio/test_gcc_phat.cpp),
# and still runs thousands of times faster than real time (bench/README.md). `interpolation_1` is the
# seed's plain parabola. The microphone distance comes from the recording's `microphones.yaml`
# (`--set microphones=config/arrays/robot_head.yaml` for a folder without one).
pipeline: audio_doa
doc: GCC-PHAT direction of arrival, voice-energy gate and per-second angle histograms of one recording
defaults:
  input: config/recordings/doa_demo
  channels: 2
  window: 1024
  hop: 512
  weighting: phat
  interpolation: 16
  microphones: ${input}/microphones.yaml
  margin_db: 10
  geometry: ${microphones}
nodes:
  mic:
    type: wav_source
    params:
      path: ${input}/audio.wav
      window: ${window}
      hop: ${hop}
      expect_channels: ${channels}
  doa:
    type: gcc_phat
    inputs:
      frames: mic.frames
    params:
      weighting: ${weighting}
      interpolation: ${interpolation}
      geometry: ${microphones}
  gate:
    type: energy_gate
    inputs:
      frames: mic.frames
    params:
      calibration: 1.0
      margin_db: ${margin_db}
  hist:
    type: doa_histogram
    inputs:
      direction: doa.direction
      voice: gate.voice
    params:
      period: 1.0
      bins: 18
  estimates:
    type: csv_sink
    inputs:
      in: doa.direction
    params:
      path: ${out}/estimates.csv
  histograms:
    type: csv_sink
    inputs:
      in: hist.histogram
    params:
      path: ${out}/histograms.csv
      stream: audio
  voice:
    type: csv_sink
    inputs:
      in: gate.voice
    params:
      path: ${out}/voice.csv
variants:
  block:
    doc: "block accumulation: cross-spectra summed over each gated second, one estimate and the GCC as a likelihood over the bins"
    nodes:
      doa:
        type: gcc_block
        inputs: {voice: gate.voice}
        params: {weighting: "${weighting}", interpolation: "${interpolation}", geometry: "${microphones}", period: 1.0,
                 histogram: likelihood}
      hist: null
      histograms: {inputs: {in: doa.histogram}}
  block_peak:
    doc: block accumulation with all of each second's mass in the bin of its summed correlation's peak
    nodes:
      doa:
        type: gcc_block
        inputs: {voice: gate.voice}
        params: {weighting: "${weighting}", interpolation: "${interpolation}", geometry: "${microphones}", period: 1.0,
                 histogram: peak}
      hist: null
      histograms: {inputs: {in: doa.histogram}}
  srp:
    doc: SRP-PHAT over the array of the `geometry` variable, the recording's microphones.yaml (set `channels` to its microphone count)
    nodes:
      doa:
        type: srp_phat
        params: {geometry: "${geometry}", weighting: "${weighting}"}
  none:
    doc: plain cross-correlation (no weighting)
    nodes:
      doa: {params: {weighting: none}}
  scot:
    doc: SCOT weighting 1/sqrt(G00·G11), auto-spectra averaged over windows (psd_smoothing)
    nodes:
      doa: {params: {weighting: scot}}
  roth:
    doc: ROTH weighting 1/G00, the left channel's auto-spectrum averaged over windows
    nodes:
      doa: {params: {weighting: roth}}
  phat_beta:
    doc: PHAT-β weighting 1/|X0·X1*|^0.7
    nodes:
      doa: {params: {weighting: phat_beta, beta: 0.7}}
  outer_peak:
    doc: "the outer of two strong correlation peaks (at least 0.7 of the highest) is the direct path: the speaker localizer's choice (docs/results.md); with plain PHAT it loses at T60 0.4 s / 10 dB"
    nodes:
      doa: {params: {outer_peak_ratio: 0.7}}
  onset:
    doc: "each bin weighted by its onset share, the power above the tail the earlier windows left (decaying 60 dB in 0.64 s): the speaker localizer's choice (docs/results.md)"
    nodes:
      doa: {params: {onset_t60: 0.64}}
  interpolation_1:
    doc: no zero padding, the seed's plain 3-point parabola
    nodes:
      doa: {params: {interpolation: 1}}
