# The follower's receiver of the air-to-air link at one tick (docs/faults.md): what it made of
# what arrived, and the counts since the start of the run.
std_msgs/Header header
uint64 tick
string status                  # ok | extrapolating (nothing new this tick) | lost (leader data too old:
                               # extremum seeking stopped, follower retreating) | recovering (data again,
                               # not yet for long enough to resume)
bool accepted                  # a new leader state was accepted this tick
float64 data_age_s             # age of the newest accepted leader state (extrapolated over this long)
uint64 received                # frames that arrived
uint64 accepted_total          # ... and passed every check
uint64 missing                 # ticks nothing arrived
uint64 rejected_nonfinite      # rejected: a NaN or infinite field
uint64 rejected_range          # rejected: a field outside its plausible range, or a position jump
uint64 rejected_stale          # rejected: not newer than the state in use (out of order, duplicate)
string last_rejection          # why the latest rejected frame was rejected ("" before any)
