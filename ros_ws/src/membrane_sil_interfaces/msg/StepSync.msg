# Lockstep barrier: sent after all messages of one step on a set of topics have been published.
# A consumer that has received `published_counts[i]` messages on `topics[i]` for every i has
# everything of this step, whatever the delivery order between topics.

# stamp: sim time of the step.
std_msgs/Header header

uint64 step
string[] topics

# Cumulative number of messages published on each topic up to and including this step.
uint64[] published_counts
