description: >
  The standing HIL scenario shortened for hil.vcan (test/hil over vcan; in the VM a simulated
  second took 20 to 35 s of wall time in CI runs): as hil_standing, with 3 s of standing before
  the push (at 7 s) in place of 10; the left-front knee's driver dies at 10 s.
physics: {dt: 0.0005}
contact: {stiffness: 1.0e5, damping: 2000}
terrain:
  - {plane: {slope_deg: 0}, friction: 0.8}
start: {pose: lying}
disturbances:
  - {start: 7.0, duration: 0.2, force: [0, 50, 0]}
faults:
  silent_joints: [LF_KFE]
  silent_after: 10.0
