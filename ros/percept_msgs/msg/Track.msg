# A person tracked by the percept master, world frame.
int64 id
# Identity from face re-identification, -1 when unknown; name: the gallery's name, if any.
int64 stable_id
string<=128 name
# On the floor under the person (m), and its velocity (m/s).
float64[3] position
float64[3] velocity
bool has_skeleton
Skeleton3 skeleton
# The person's height (m; 0 when unknown).
float64 height_m
bool fallen
# Nanoseconds on the master's clock.
int64 first_seen_ns
int64 last_seen_ns
float32 confidence
