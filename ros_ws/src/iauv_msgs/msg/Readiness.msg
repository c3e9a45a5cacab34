# A participant's readiness (topic stack/node_ready, latched, one sample per node), or the stack's
# verdict over every participant (topic stack/ready, latched): the start-up handshake of contract v2
# (docs/interfaces.md, "Start-up"). A simulator does not start its first tick before stack/ready says
# ready, when some node publishes that topic.
std_msgs/Header header
string node                 # the participant's fully qualified node name, or "stack" on stack/ready
bool ready
string detail               # what it still waits for, when not ready
uint8 contract_version
