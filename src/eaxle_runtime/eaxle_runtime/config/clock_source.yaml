# The clock source's stepping under ROS 2 (eaxle_runtime.clock_source; only the node started with
# clock_source=True, the plant `sim`, reads these).
/**:
  ros__parameters:
    clock:
      rate: 1.0                 # 1, real time; 0 = as fast as the lockstep handshake allows
      lockstep: false           # true: wait for every lockstep topic's answer to each step (in real time: until its deadline)
      lockstep_topics: [/eaxle/axle_cmd]   # topics answering each step (type from eaxle_runtime.interface)
      lockstep_timeout: 1.0     # s of wall time per step before stepping anyway (rate 0; counted, logged)
      wait_for_subscribers: 0   # /clock subscribers to wait for before the first step
      subscribers: []           # 'topic=N': subscribers each topic must have before the first step
      start_timeout: 30.0       # s of wall time to wait for them
      start_delay: 0.5          # s of wall time after that, for other processes' publishers still matching
