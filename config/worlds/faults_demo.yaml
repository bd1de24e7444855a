description: Flat ground with every fault the emulator has, for trying the controller's safety layer.
terrain:
  - {plane: {slope_deg: 0}, friction: 0.8}
drivers: {latency: 0.0002, watchdog: 0.05, coulomb_friction: 0.05, viscous_friction: 0.02, encoder_bits: 14}
imu: {gyro_noise: 0.002, accel_noise: 0.02, gyro_bias: [0.001, -0.002, 0.0005], accel_bias: [0.02, 0, -0.01]}
faults:
  frame_loss: 0.05
  extra_delay: 0.0
  silent_joints: [RH_KFE]
  silent_after: 5.0
  imu_dropout_after: 10.0
  seed: 7
disturbances:
  - {start: 2.0, duration: 0.2, force: [0, 100, 0]}
