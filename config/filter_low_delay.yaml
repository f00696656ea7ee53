# ik_node's lower-delay kinematics filter for 100 Hz sensor sets: full_chain.launch
# ik_filter:=low_delay loads it over the default (config/sensors_100hz.yaml: the 6 Hz
# lowpass_smooth, 100 ms). A local polynomial of degree 4 over 21 samples with the output 5 behind
# the newest = 50 ms of stated delay (Kinematics.delay). Less delay, more noise: qdd (which ID
# turns into joint moments) carries 0.85 rad/s^2 at 0.1 deg of sensor noise against the
# default's 0.37 (README "Latency", "Force plates as the wrench source"; test_filter_realtime
# DelayNoiseTradeOffAt100Hz, test_id_ground_reaction At100HzTheDefaultFilterMeetsIssue13WithThePlates).
# filter:= / filter_window:= / filter_delay:= override this too.
ik_node:
  filter: local_polynomial
  filter_window: 21               # samples
  filter_degree: 4
  filter_delay: 5                 # samples: 50 ms at 100 Hz
