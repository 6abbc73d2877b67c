# What the air-to-air link delivers to the follower at one tick (docs/faults.md).
# header.stamp: the tick of delivery; leader.header.stamp and leader.tick: when the leader
# measured the state it carries (older than this tick by the link's latency).
std_msgs/Header header
uint64 tick
bool received                  # false: nothing arrived this tick (dropout, burst, blackout, loss, in flight)
string fault                   # what the channel did to the state the leader sent this tick: none | dropped |
                               # burst | blackout | lost | corrupt_nan | corrupt_range (truth, for the record;
                               # the follower's receiver never reads it)
fflight_msgs/AircraftState leader   # the state as received (zeros when nothing arrived)
