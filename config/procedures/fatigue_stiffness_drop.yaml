# A complete fatigue test in a few seconds of bench time: preload, 10 Hz sine cycles until the specimen's stiffness
# falls 10 % below its reference (the mean over cycles 11-30, as fatigue standards define failure), then unload.
# The bench's specimen degrades from t = 4 s, so the test ends by itself; on a rig, leave `parameters` out.
# Run it:  hydraulic-loading simulate constant_force --procedure config/procedures/fatigue_stiffness_drop.yaml
name: fatigue to a 10 % stiffness drop
max_duration: 30.0
stiffness_reference: {skip: 10, cycles: 20}
sn_curve: {strength_coefficient: 2.0e+4, exponent: -0.1}
parameters:
  plant.stiffness_degradation_start: 4.0
  plant.stiffness_degradation_rate: 1.0e+4
  safety.stiffness_drop_pct: 40.0  # the supervisor's limit stays above the test's end criterion
steps:
  - {name: preload, ramp: {level: 600.0, duration: 0.5}}
  - name: cycling
    cycles: {waveform: sine, mean: 600.0, amplitude: 200.0, frequency: 10.0, taper_in: 2}
    end:
      - {stiffness_drop_pct: 10.0, action: next}
      - {damage: 1.0, action: next}
  - {name: unload, ramp: {level: 0.0, duration: 0.5}}
