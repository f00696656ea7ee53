# ik_node at the 100 Hz of the x-IMU3 and OpenGo sensors (full_chain.launch: the simulators
# resample the trial to 100 Hz, hardware streams at 100 Hz, a recorded bag holds 100 Hz):
# the filter window and delay keep the time spans of config/pipeline.yaml's 60 Hz settings.
ik_node:
  rate: 100.0                     # Hz (filter grid); the launch scales it with rate_scale
  filter_memory: 31               # samples (lowpass_smooth): 0.3 s, as 19 at 60 Hz
  filter_window: 31               # samples (local_polynomial): 0.3 s
  filter_delay: 10                # samples: 0.1 s
  # Lower delay, more noise (full_chain.launch filter:=local_polynomial filter_window:=21
  # filter_delay:=5 = 50 ms, or 15 / 3 = 30 ms; the delay/noise numbers: README "Latency",
  # test_filter_realtime).
