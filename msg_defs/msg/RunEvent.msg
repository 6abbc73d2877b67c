# What a node of a distributed run says about the run itself (topic /fflight/events):
# "ready" once its publishers and subscriptions are matched, "progress" (recorder: every
# tick up to `tick` is recorded), "stopped" (the formation was lost; `detail` says how),
# "done" (the clock ran the last tick), "error" (a node failed; `detail` says why).
std_msgs/Header header
uint64 tick
string node
string event
string detail
