# The sampled telemetry of one run in one message. A sim node sends it instead of the
# run's odometry, joint states, IMU, wheel forces, TF and ruts when it publishes a kept run
# again (a replay) and a recorder is the only subscriber of those topics; the recorder
# writes every entry to the channel of its own topic, as if it had come on that topic.
# Entry k is the CDR-serialized message data[ends[k-1]:ends[k]] (with ends[-1] = 0) of the
# topic topics[topic_of[k]], published at stamps[k] (sender's clock, ns since the epoch).

string[] topics
uint16[] topic_of
int64[] stamps
uint32[] ends
uint8[] data
