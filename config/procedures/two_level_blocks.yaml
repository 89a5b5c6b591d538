# A two-level block programme: 600 +- 200 N and 600 +- 400 N at 10 Hz, 500 and 100 cycles a block, 100 blocks
# (60 000 cycles, 6 000 s), with a dwell between blocks; the test ends early at 10 % stiffness drop or a Miner
# damage of 1 against the S-N curve below.
name: two-level blocks
max_duration: 7000.0
sn_curve: {strength_coefficient: 5.0e+4, exponent: -0.1}
end:
  - {stiffness_drop_pct: 10.0, action: stop}
  - {damage: 1.0, action: stop}
steps:
  - {name: preload, ramp: {level: 600.0, duration: 1.0}}
  - block:
      repeat: 100
      steps:
        - {name: low, cycles: {mean: 600.0, amplitude: 200.0, frequency: 10.0, count: 500}}
        - {name: high, cycles: {mean: 600.0, amplitude: 400.0, frequency: 10.0, count: 100}}
        - {name: dwell, dwell: {duration: 0.5}}
  - {name: unload, ramp: {level: 0.0, duration: 1.0}}
