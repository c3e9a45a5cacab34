# A participant's readiness (topic stack/node_ready, latched, one sample per node), or the stack's
# verdict over every participant (topic stack/ready, latched): the start-up handshake of contract v2
# (docs/interfaces.md, "Start-up"). A simulator does not start its first tick before stack/ready says
# ready, when some node publishes that topic.
std_msgs/Header header
string node                 # the participant's fully qualified node name, or "stack" on stack/ready
bool ready
string detail               # what it still waits for, when not ready
uint8 contract_version
string[] published_topics   # every topic the node publishes (fully qualified), so that a recorder can
                            # subscribe to them before the first tick
string[] recorded_topics    # a recorder's: every topic it is subscribed to; the stack is ready only
                            # when each recorder among the participants records every participant's topics
