description: >
  A robot as a bring-up finds it: one joint of each kind of setup error (for the joint names the
  a30 and the m9 share), for the bring-up tools to find and fix. Not a robot to walk on.
terrain:
  - {plane: {slope_deg: 0}, friction: 0.8}
start: {pose: lying}
setup:
  joints:
    LF_KFE: {zero_error: 0.2}
    LF_HFE: {turns: 1}
    RF_KFE: {reversed: true}
    LH_HAA: {missing: true}
    LH_KFE: {actuator: ak70-10}
    RH_HFE: {random_power_up: true}
    RF_HFE: {id: 9}
  swapped_ids: [[RH_HAA, RH_KFE]]
  seed: 3
