# ik_node's lower-delay kinematics filter for 100 Hz sensor sets: full_chain.launch
# ik_filter:=low_delay loads it over the default (config/sensors_100hz.yaml). 21 samples with the
# output 5 behind the newest = 50 ms of stated delay (Kinematics.delay); the filter kind and degree
# stay the default's. Less delay, more noise: qdd (which ID turns into joint moments) carries
# about 4x the sensor noise of a 100 ms window (README "Latency", test_filter_realtime
# DelayNoiseTradeOffAt100Hz). filter_window:= / filter_delay:= override this too.
ik_node:
  filter_window: 21               # samples
  filter_delay: 5                 # samples: 50 ms at 100 Hz
