description: The sudden patch of friction 0.2 on ground of 0.8 (slippery_trot as it is), ten seeds per robot.
scenarios: [slippery_trot]
robots: [a30, m9]
seeds: {from: 1, to: 10, step: 1}
