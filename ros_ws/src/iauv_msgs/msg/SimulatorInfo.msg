# What a simulator tells the stack before its first tick (topic simulator/info, latched), contract v2
# (docs/interfaces.md, "Versions"). A simulator that publishes none speaks contract version 1.
uint8 contract_version
string name                  # e.g. iauv_sim
string stepping              # lockstep or realtime
int64 control_period_ns      # one tick [ns]; tick k is stamped k * control_period_ns from sim time 0
float64 realtime_factor      # realtime stepping: sim seconds per wall second
uint64 session               # changes whenever the simulator starts its time again (a restart)
string[] published_topics    # every topic it publishes (relative names), so that recorders can match them
