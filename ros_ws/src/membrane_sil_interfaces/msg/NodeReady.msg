# Start-up handshake on /sil/ready (transient local): a node publishes it once all its
# publishers have matched their expected subscribers; sim_node starts stepping when all
# expected nodes are ready.

std_msgs/Header header
string node_name
